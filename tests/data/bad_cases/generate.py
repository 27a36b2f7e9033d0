#!/usr/bin/env python3
"""Writes the hostile-input corpus: one malformed channel case per file, and expected.tsv.

Each case is the valid base case below with one fault. expected.tsv lists, for each file, the
exit code (always 2: bad input) and a substring that the one-line error message must contain
(the key at fault, or "invalid TOML"). tests/unit/test_bad_input.cpp runs `rbcsph run` on each.
The files are committed; rerun this script (from any directory) after changing a case.
"""
import random
from pathlib import Path

HERE = Path(__file__).resolve().parent

BASE = """\
[case]
kind = "channel"

[domain]
length = 2.5e-4
width = 1.0e-3

[fluid]
spacing = 2.5e-5
density = 1000.0
viscosity = 1.0e-3
sound_speed = "auto"
eos = "linear"

[sph]
h_over_dx = 1.3

[drive]
body_force = 2.0e-4

[walls]
bottom_velocity = 0.0
top_velocity = 0.0

[time]
end = 0.9
dt = "auto"

[output]
interval = 0.0225
"""


def sub(old, new, text=BASE):
    """The base with the first line starting with `old` replaced by `new` (must exist)."""
    lines = text.splitlines(keepends=True)
    for i, line in enumerate(lines):
        if line.startswith(old):
            lines[i] = new + "\n"
            return "".join(lines)
    raise KeyError(old)


def add(section, line, text=BASE):
    """The base with `line` added at the end of `[section]` (created at the end if missing)."""
    head = f"[{section}]\n"
    if head not in text:
        return text + f"\n{head}{line}\n"
    start = text.index(head) + len(head)
    nxt = text.find("\n[", start)
    nxt = len(text) if nxt < 0 else nxt + 1
    return text[:nxt].rstrip("\n") + f"\n{line}\n\n" + text[nxt:].lstrip("\n")


def drop(prefix, text=BASE):
    return "".join(l for l in text.splitlines(keepends=True) if not l.startswith(prefix))


def region(lo="[0.0, 5.0e-4]", hi="[2.5e-4, 1.0e-3]", density="1000.0", viscosity="5.0e-3", shape='"box"',
           extra=None):
    """A [[region]] table (the upper half of the base channel unless told), one key left out when None."""
    keys = [("shape", shape), ("lo", lo), ("hi", hi), ("density", density), ("viscosity", viscosity)]
    text = "\n[[region]]\n" + "".join(f"{k} = {v}\n" for k, v in keys if v is not None)
    return text + (extra + "\n" if extra else "")


# A cell in a stenosed capillary (cases/stenosis.toml, shortened): the base of the cases with a
# cell among [[wall]] bodies.
CELL = """\
[case]
kind = "cell"

[domain]
length = 30.0e-6
width = 10.0e-6

[fluid]
spacing = 0.2e-6

[membrane]
orientation = "along"
centre_x = 6.0e-6
centre_y = 5.0e-6

[drive]
body_force = 234.0

[[wall]]
shape = "stenosis"
centre_x = 15.0e-6
length = 10.0e-6
severity = 0.4

[time]
end = 1.0e-5

[output]
interval = 5.0e-6
"""

# Walls as bodies: the channel base with its [walls] plates given as [[wall]] tables.
WALLS = drop("bottom_velocity", drop("top_velocity", drop("[walls]"))) + """
[[wall]]
shape = "plate"
y = 0.0
solid = "below"

[[wall]]
shape = "plate"
y = 1.0e-3
solid = "above"
"""


def walls(*tables, base=WALLS.split("\n[[wall]]")[0] + "\n"):
    """The channel base with these [[wall]] tables (each a string of key = value lines)."""
    return base + "".join("\n[[wall]]\n" + t.strip() + "\n" for t in tables)


def cells(*tables):
    """The cell-in-a-stenosis base with these [[cell]] tables in place of membrane's placement."""
    base = drop("orientation =", drop("centre_x = 6", drop("centre_y =", CELL)))
    return base + "".join("\n[[cell]]\n" + t.strip() + "\n" for t in tables)


PLATES = ('shape = "plate"\ny = 0.0\nsolid = "below"', 'shape = "plate"\ny = 1.0e-3\nsolid = "above"')

# Outline files the polygon cases name (relative to the case file).
OUTLINES = {
    "outline_bowtie.csv": "x,y\n1e-4,1e-4\n2e-4,3e-4\n2e-4,1e-4\n1e-4,3e-4\n",
    "outline_two_points.csv": "x,y\n1e-4,1e-4\n2e-4,1e-4\n",
    "outline_repeated.csv": "x,y\n1e-4,1e-4\n2e-4,1e-4\n2e-4,3e-4\n2e-4,1e-4\n1e-4,3e-4\n",
    "outline_bad_number.csv": "x,y\n1e-4,1e-4\n2e-4,abc\n1e-4,3e-4\n",
    "outline_outside.csv": "x,y\n1e-4,1e-4\n2e-4,1e-4\n2e-4,1.2e-3\n",
    "outline_seams.csv": "x,y\n0,0\n2.5e-4,0\n2.5e-4,1e-3\n0,5e-4\n",
}

rng = random.Random(20261214)
garbage = bytes(rng.randrange(256) for _ in range(4096))
garbage_no_nul = bytes(b if b else 1 for b in garbage)
invalid_utf8 = sub('eos = ', 'eos = "lin\\u00e9ar"').encode().replace(b"\\u00e9", b"\xc3\x28")

# (file, contents, substring of the message, what the fault is)
CASES = [
    # --- TOML syntax -------------------------------------------------------------------------
    ("syntax_missing_value", sub("length =", "length ="), "invalid TOML", "key with no value"),
    ("syntax_unclosed_table", sub("[domain]", "[domain"), "invalid TOML", "table header not closed"),
    ("syntax_unclosed_string", sub("eos =", 'eos = "linear'), "invalid TOML", "string not closed"),
    ("syntax_duplicate_key", add("domain", "width = 2.0e-3"), "invalid TOML", "key given twice"),
    ("syntax_duplicate_table", BASE + "\n[fluid]\ndensity = 1.0\n", "invalid TOML", "table given twice"),
    ("syntax_bare_word", sub("eos =", "eos = linear"), "invalid TOML", "string without quotes"),
    ("syntax_integer_overflow", add("limits", "max_particles = 99999999999999999999"), "invalid TOML",
     "integer beyond 64 bits"),
    ("syntax_leading_zero", sub("density =", "density = 01000.0"), "invalid TOML", "number with a leading zero"),
    ("syntax_key_without_equals", sub("density =", "density 1000.0"), "invalid TOML", "no '='"),
    ("syntax_unclosed_array", add("fluid", "extra = [1, 2"), "invalid TOML", "array not closed"),
    ("syntax_python_style", sub("length =", "length: 2.5e-4"), "invalid TOML", "YAML/Python syntax"),
    ("syntax_deep_nesting", add("fluid", "deep = " + "[" * 2000 + "]" * 2000), "invalid TOML",
     "arrays nested 2000 deep"),
    ("binary_garbage", garbage, "invalid TOML", "4 kB of random bytes (with NUL)"),
    ("binary_garbage_no_nul", garbage_no_nul, "invalid TOML", "4 kB of random bytes, no NUL"),
    ("binary_invalid_utf8", invalid_utf8, "invalid TOML", "invalid UTF-8 in a string"),
    ("binary_nul_in_comment", BASE.encode() + b"# trailing \x00 comment\n", "NUL", "NUL byte"),
    # --- empty or incomplete -----------------------------------------------------------------
    ("empty", "", "domain.length", "empty file"),
    ("comment_only", "# nothing but a comment\n", "domain.length", "no keys at all"),
    ("missing_width", drop("width ="), "domain.width", "required key missing"),
    ("missing_spacing", drop("spacing ="), "fluid.spacing", "required key missing"),
    ("missing_end", drop("end ="), "time.end", "required key missing"),
    # --- wrong types -------------------------------------------------------------------------
    ("type_length_string", sub("length =", 'length = "2.5e-4"'), "domain.length", "number as a string"),
    ("type_width_bool", sub("width =", "width = true"), "domain.width", "boolean for a length"),
    ("type_spacing_array", sub("spacing =", "spacing = [2.5e-5]"), "fluid.spacing", "array for a number"),
    ("type_density_table", sub("density =", "density = { value = 1000.0 }"), "fluid.density",
     "inline table for a number"),
    ("type_eos_number", sub("eos =", "eos = 1"), "fluid.eos", "integer option code for a name"),
    ("type_frames_integer", add("output", "frames = 1"), "output.frames", "1 for true"),
    ("type_dt_date", sub("dt =", "dt = 1979-05-27"), "time.dt", "a date for a time step"),
    ("type_sound_speed_word", sub("sound_speed =", 'sound_speed = "fast"'), "fluid.sound_speed",
     "a string other than auto"),
    ("type_kind_number", sub("kind =", "kind = 3"), "case.kind", "integer for the case kind"),
    ("type_max_particles_fraction", add("limits", "max_particles = 1.5"), "limits.max_particles",
     "fraction for a count"),
    ("type_domain_not_table", drop("length =", drop("width =", drop("[domain]"))).replace(
        "[case]", "domain = 5\n\n[case]"), "domain.length", "a number where a section belongs"),
    ("type_array_of_tables", sub("[fluid]", "[[fluid]]"), "fluid.spacing", "array of tables for a section"),
    ("type_h_over_dx_auto", sub("h_over_dx =", 'h_over_dx = "auto"'), "sph.h_over_dx", "auto where none exists"),
    # --- NaN and infinity --------------------------------------------------------------------
    ("nan_spacing", sub("spacing =", "spacing = nan"), "fluid.spacing", "NaN"),
    ("inf_length", sub("length =", "length = inf"), "domain.length", "+inf"),
    ("neg_inf_body_force", sub("body_force =", "body_force = -inf"), "drive.body_force", "-inf"),
    ("nan_viscosity", sub("viscosity =", "viscosity = -nan"), "fluid.viscosity", "-NaN"),
    ("inf_end", sub("end =", "end = +inf"), "time.end", "+inf end time"),
    ("nan_wall_velocity", sub("top_velocity =", "top_velocity = nan"), "walls.top_velocity", "NaN velocity"),
    ("huge_body_force", sub("body_force =", "body_force = 1.0e308"), "limits.max_steps",
     "finite but absurd force: auto dt underflows"),
    # --- negative or zero --------------------------------------------------------------------
    ("zero_length", sub("length =", "length = 0.0"), "domain.length", "zero length"),
    ("negative_width", sub("width =", "width = -1.0e-3"), "domain.width", "negative width"),
    ("zero_spacing", sub("spacing =", "spacing = 0"), "fluid.spacing", "zero spacing"),
    ("negative_density", sub("density =", "density = -1000.0"), "fluid.density", "negative density"),
    ("zero_viscosity", sub("viscosity =", "viscosity = 0.0"), "fluid.viscosity", "inviscid"),
    ("negative_sound_speed", sub("sound_speed =", "sound_speed = -1.0"), "fluid.sound_speed", "negative c"),
    ("zero_end", sub("end =", "end = 0.0"), "time.end", "zero duration"),
    ("negative_dt", sub("dt =", "dt = -1.0e-6"), "time.dt", "negative step"),
    ("zero_interval", sub("interval =", "interval = 0.0"), "output.interval", "zero output interval"),
    ("negative_repulsion", add("walls", "repulsion = -1.0"), "walls.repulsion", "negative repulsion"),
    ("negative_background_pressure", add("fluid", "background_pressure = -5.0"), "fluid.background_pressure",
     "negative background pressure"),
    ("zero_safety", add("time", "safety = 0.0"), "time.safety", "zero safety factor"),
    ("safety_above_one", add("time", "safety = 1.5"), "time.safety", "safety factor above 1"),
    # --- geometry ----------------------------------------------------------------------------
    ("spacing_larger_than_width", sub("spacing =", "spacing = 2.0e-3"), "fluid.spacing", "dx > width"),
    ("spacing_larger_than_length", sub("spacing =", "spacing = 5.0e-4"), "domain.length", "dx > length"),
    ("width_not_multiple", sub("width =", "width = 1.01e-3"), "domain.width", "width / dx = 40.4"),
    ("length_not_multiple", sub("length =", "length = 2.6e-4"), "domain.length", "length / dx = 10.4"),
    ("length_below_kernel", sub("length =", "length = 5.0e-5"), "domain.length", "2 particles along x"),
    # --- sizes beyond the limits -------------------------------------------------------------
    ("huge_particle_count", sub("spacing =", "spacing = 1.0e-9"), "limits.max_particles", "2.5e11 particles"),
    ("huge_count_beyond_int", sub("length =", "length = 1.0e3", sub("spacing =", "spacing = 1.0e-9")),
     "limits.max_particles", "1e12 particles along x (beyond a 32-bit int)"),
    ("huge_memory", add("limits", "max_particles = 2000000000", sub("spacing =", "spacing = 6.25e-8")),
     "limits.max_memory_bytes", "6.4e7 particles: allowed by count, about 16 GB of memory"),
    ("memory_limit_tiny", add("limits", "max_memory_bytes = 1000"), "limits.max_memory_bytes",
     "a memory limit below the case's needs"),
    ("max_particles_zero", add("limits", "max_particles = 0"), "limits.max_particles", "limit of zero"),
    ("max_particles_negative", add("limits", "max_particles = -5"), "limits.max_particles", "negative limit"),
    ("too_many_steps", sub("dt =", "dt = 1.0e-20"), "limits.max_steps", "9e19 steps"),
    ("too_many_frames", sub("interval =", "interval = 1.0e-12"), "limits.max_frames", "9e11 frames"),
    ("auto_dt_too_many_steps", sub("sound_speed =", "sound_speed = 1.0e15"), "limits.max_steps",
     "c so large that the auto CFL step needs >1e9 steps"),
    # --- out-of-range values -----------------------------------------------------------------
    ("h_over_dx_low", sub("h_over_dx =", "h_over_dx = 0.5"), "sph.h_over_dx", "h below dx"),
    ("h_over_dx_high", sub("h_over_dx =", "h_over_dx = 3"), "sph.h_over_dx", "h above 2 dx"),
    # --- bad names ---------------------------------------------------------------------------
    ("bad_eos", sub("eos =", 'eos = "tiat"'), "fluid.eos", "misspelt equation of state"),
    ("bad_eos_case", sub("eos =", 'eos = "Linear"'), "fluid.eos", "names are case-sensitive"),
    ("bad_kind", sub("kind =", 'kind = "chanel"'), "case.kind", "misspelt case kind"),
    # --- time --------------------------------------------------------------------------------
    ("dt_larger_than_end", sub("dt =", "dt = 1.0"), "time.dt", "dt > end"),
    ("interval_larger_than_end", sub("interval =", "interval = 2.0"), "output.interval", "interval > end"),
    ("auto_sound_speed_without_flow", sub("body_force =", "body_force = 0.0"), "fluid.sound_speed",
     "auto c with no flow scale"),
    # --- unknown keys ------------------------------------------------------------------------
    ("unknown_key_misspelt", sub("viscosity =", "viscosty = 1.0e-3"), "fluid.viscosty", "misspelt key"),
    ("unknown_section_misspelt", sub("[drive]", "[drvie]"), "drvie.body_force", "misspelt section"),
    ("unknown_top_level_key", "title = \"x\"\n" + BASE, "title", "key outside any section"),
    ("unknown_empty_section", BASE + "\n[walss]\n", "walss", "misspelt empty section"),
    ("unknown_quoted_dotted_key", '"fluid.spacing" = 2.5e-5\n' + BASE, "unknown key",
     "a top-level key whose name holds a dot"),
    ("unknown_key_with_newline", '"a\\nb" = 1\n' + BASE, "unknown key", "key holding a newline"),
    ("unknown_key_case", sub("spacing =", "Spacing = 2.5e-5\nspacing = 2.5e-5"), "fluid.Spacing",
     "keys are case-sensitive"),
    ("unknown_nested_table", add("fluid", "[fluid.extra]\nx = 1"), "fluid.extra.x", "a sub-table"),
    ("unknown_deep_dotted_key", ".".join(f"k{i}" for i in range(300)) + " = 1\n" + BASE, "unknown key",
     "a key 300 tables deep"),
    # --- fluids of their own (issue 14): [[region]] tables and the viscous step ----------------
    ("region_zero_viscosity", BASE + region(viscosity="0.0"), "region[0].viscosity", "an inviscid region"),
    ("region_negative_viscosity", BASE + region(viscosity="-5.0e-3"), "region[0].viscosity",
     "a negative viscosity"),
    ("region_zero_density", BASE + region(density="0.0"), "region[0].density", "a massless region"),
    ("region_negative_density", BASE + region(density="-1000.0"), "region[0].density", "a negative density"),
    ("region_outside_box", BASE + region(hi="[2.5e-4, 2.0e-3]"), "region[0].hi", "reaching above the channel"),
    ("region_below_box", BASE + region(lo="[0.0, -1.0e-4]"), "region[0].lo", "reaching below the channel"),
    ("region_overlap", BASE + region() + region(lo="[0.0, 7.5e-4]", hi="[1.0e-4, 9.0e-4]"), "region[1].lo",
     "two regions overlapping"),
    ("region_empty_box", BASE + region(hi="[2.5e-4, 5.0e-4]"), "region[0].hi", "lo = hi along y"),
    ("region_no_site", BASE + region(hi="[2.5e-4, 5.1e-4]"), "region[0].lo", "a box between lattice rows"),
    ("region_bad_shape", BASE + region(shape='"circle"'), "region[0].shape", "a shape that does not exist"),
    ("region_lo_three_numbers", BASE + region(lo="[0.0, 5.0e-4, 0.0]"), "region[0].lo", "a 3D corner"),
    ("region_lo_string", BASE + region(lo='"0, 5e-4"'), "region[0].lo", "a corner as a string"),
    ("region_missing_viscosity", BASE + region(viscosity=None), "region[0].viscosity", "required key missing"),
    ("region_unknown_key", BASE + region(extra="viscosty = 1.0e-3"), "region[0].viscosty",
     "misspelt key inside a region"),
    ("region_not_tables", add("fluid", "region = 5").replace("[fluid]\nregion = 5", "[fluid]").replace(
        "[case]", "region = 5\n\n[case]"), "region", "a number where [[region]] tables belong"),
    ("viscosity_method_bad", add("time", 'viscosity = "crank-nicolson"'), "time.viscosity",
     "a viscous step that does not exist"),
    ("viscosity_tolerance_zero", add("time", "viscosity_tolerance = 0.0"), "time.viscosity_tolerance",
     "a zero solver tolerance"),
    ("viscosity_tolerance_negative", add("time", "viscosity_tolerance = -1.0e-6"), "time.viscosity_tolerance",
     "a negative solver tolerance"),
    ("viscosity_tolerance_one", add("time", "viscosity_tolerance = 1.0"), "time.viscosity_tolerance",
     "a tolerance that accepts any guess"),
    ("viscosity_max_iterations_zero", add("time", "viscosity_max_iterations = 0"), "time.viscosity_max_iterations",
     "no iteration allowed"),
    # --- values that must not break the one-line message ------------------------------------
    ("multiline_string_value", sub("eos =", 'eos = """lin\near"""'), "fluid.eos", "a value with a newline"),
    ("long_string_value", sub("eos =", 'eos = "' + "x" * 100000 + '"'), "fluid.eos", "a 100 kB value"),
    # --- walls of any shape (issue 12) --------------------------------------------------------
    ("wall_polygon_self_crossing", walls(*PLATES, 'shape = "polygon"\nfile = "outline_bowtie.csv"\nsolid = "inside"'),
     "crosses itself", "an outline whose edges cross"),
    ("wall_polygon_two_vertices", walls(*PLATES, 'shape = "polygon"\nfile = "outline_two_points.csv"\nsolid = "inside"'),
     "at least 3", "an outline of two vertices"),
    ("wall_polygon_repeated_point", walls(*PLATES, 'shape = "polygon"\nfile = "outline_repeated.csv"\nsolid = "inside"'),
     "vertices 2 and 4", "an outline with a vertex given twice"),
    ("wall_polygon_bad_number", walls(*PLATES, 'shape = "polygon"\nfile = "outline_bad_number.csv"\nsolid = "inside"'),
     "expected two finite numbers", "an outline with a word for a number"),
    ("wall_polygon_missing_file", walls(*PLATES, 'shape = "polygon"\nfile = "no_such_outline.csv"\nsolid = "inside"'),
     "cannot open outline file", "an outline file that does not exist"),
    ("wall_polygon_outside_box", walls(*PLATES, 'shape = "polygon"\nfile = "outline_outside.csv"\nsolid = "inside"'),
     "lies outside the box", "an outline beyond the box"),
    ("wall_polygon_seams_mismatch", walls('shape = "polygon"\nfile = "outline_seams.csv"\nsolid = "outside"'),
     "do not match", "a periodic outline that does not continue into the next period"),
    ("wall_circle_outside_box", walls(*PLATES, 'shape = "circle"\ncentre = [1.25e-4, 9.5e-4]\nradius = 1.0e-4\nsolid = "inside"'),
     "leaves the box", "a circle beyond the box"),
    ("wall_circle_meets_own_image", walls(*PLATES, 'shape = "circle"\ncentre = [1.25e-4, 5.0e-4]\nradius = 1.2e-4\nsolid = "inside"'),
     "own periodic image", "a circle as wide as the periodic length"),
    ("wall_circle_centre_scalar", walls(*PLATES, 'shape = "circle"\ncentre = 5.0e-4\nradius = 1.0e-4\nsolid = "inside"'),
     "wall[2].centre", "a number for a point"),
    ("wall_walls_leave_no_fluid", walls('shape = "plate"\ny = 1.0e-3\nsolid = "below"'), "leave no fluid",
     "a plate with everything below it solid"),
    ("wall_no_wall_to_the_edge", walls('shape = "circle"\ncentre = [1.25e-4, 5.0e-4]\nradius = 5.0e-5\nsolid = "inside"'),
     "box edge y = 0", "an obstacle but no plates: fluid meets the box's bottom"),
    ("wall_closed_box_no_wall", add("domain", "periodic = false", walls(*PLATES)), "domain.periodic",
     "a closed box of plates only: fluid meets its ends"),
    ("closed_box_with_plates", add("domain", "periodic = false"), "domain.periodic",
     "a closed box with the [walls] plates only"),
    ("wall_severity_above", walls('shape = "stenosis"\nlength = 2.0e-4\nseverity = 0.95'), "wall[0].severity",
     "severity beyond 0.9"),
    ("wall_severity_negative", walls('shape = "stenosis"\nlength = 2.0e-4\nseverity = -0.1'), "wall[0].severity",
     "negative severity"),
    ("wall_stenosis_longer_than_period", walls('shape = "stenosis"\nlength = 5.0e-4\nseverity = 0.3'),
     "wall[0].length", "a bump longer than the periodic length"),
    ("wall_unknown_shape", walls('shape = "square"\ny = 0.0'), "wall[0].shape", "a shape that does not exist"),
    ("wall_missing_shape", walls('y = 0.0\nsolid = "below"', PLATES[1]), "wall[0].shape", "a table without its shape"),
    ("wall_key_of_another_shape", walls('shape = "plate"\ny = 0.0\nsolid = "below"\nradius = 1.0e-4', PLATES[1]),
     "wall[0].radius", "a circle's key in a plate"),
    ("wall_plate_outside_box", walls('shape = "plate"\ny = -1.0e-4\nsolid = "below"', PLATES[1]), "wall[0].y",
     "a plate below the box"),
    ("wall_bad_solid", walls('shape = "plate"\ny = 0.0\nsolid = "inside"', PLATES[1]), "wall[0].solid",
     "a circle's side for a plate"),
    ("wall_with_legacy_velocity", walls(*PLATES) + "\n[walls]\ntop_velocity = 1.0e-5\n", "walls.top_velocity",
     "a [walls] plate velocity beside [[wall]] tables"),
    ("wall_as_table", WALLS.split("\n[[wall]]")[0] + "\n[wall]\nshape = \"plate\"\n", "expected [[wall]] tables",
     "[wall] instead of [[wall]]"),
    ("wall_misspelt_array", WALLS.replace("[[wall]]", "[[walls]]"), "walls[0].shape", "[[walls]] for [[wall]]"),
    ("cell_overlaps_wall", sub("orientation =", 'orientation = "across"', sub("centre_x =", "centre_x = 15.0e-6", CELL)),
     "overlaps a wall", "a cell placed across the throat, taller than it"),
    ("cell_inside_wall", sub("centre_y =", "centre_y = 1.0e-6", sub("centre_x =", "centre_x = 15.0e-6", CELL)), "lies inside a wall",
     "a cell centred inside the stenosed wall"),
    ("cell_angle_contradicts_orientation", add("membrane", "angle = 0.5", CELL), "membrane.angle",
     "an angle that is not the orientation's"),
    ("cells_overlap", cells("centre = [6.0e-6, 5.0e-6]\nangle = 0.0", "centre = [9.0e-6, 5.5e-6]\nangle = 0.0"),
     "overlaps cell[0]", "two given cells 3 um apart (each 7.6 um long)"),
    ("cells_overlap_across_seam", cells("centre = [1.0e-6, 5.0e-6]\nangle = 0.0", "centre = [29.0e-6, 5.0e-6]\nangle = 0.0"),
     "overlaps cell[0]", "two given cells overlapping across the periodic seam"),
    ("cell_outside_box", cells("centre = [6.0e-6, 12.0e-6]\nangle = 0.0"), "cell[0].centre", "a centre above the box"),
    ("cell_table_inside_wall", cells("centre = [6.0e-6, 5.0e-6]\nangle = 0.0", "centre = [15.0e-6, 1.0e-6]\nangle = 0.0"),
     "lies inside a wall", "the second cell centred inside the stenosed wall"),
    ("cell_table_overlaps_wall", cells("centre = [15.0e-6, 5.0e-6]\nangle = 1.5707963"), "overlaps a wall",
     "a cell standing across the throat"),
    ("cell_stiffness_zero", cells("centre = [6.0e-6, 5.0e-6]\nstiffness_scale = 0.0"), "cell[0].stiffness_scale",
     "stiffness_scale 0"),
    ("cell_stiffness_negative", cells("centre = [6.0e-6, 5.0e-6]\nstiffness_scale = -2.0"), "cell[0].stiffness_scale",
     "a negative stiffness_scale"),
    ("cell_missing_centre", cells("angle = 0.0"), "cell[0].centre", "a [[cell]] table without its centre"),
    ("cell_table_and_membrane_centre", add("membrane", "centre_x = 6.0e-6", cells("centre = [6.0e-6, 5.0e-6]")),
     "membrane.centre_x", "[[cell]] tables beside membrane.centre_x"),
    ("cells_hematocrit_unreachable", drop("orientation =", drop("centre_x = 6", drop("centre_y =", CELL))) +
     "\n[cells]\nhematocrit = 0.8\nattempts = 200\n", "reached", "a hematocrit of 0.8 that random placement cannot reach"),
    ("cells_population_and_tables", cells("centre = [6.0e-6, 5.0e-6]") + "\n[cells]\nhematocrit = 0.1\n",
     "cells.hematocrit", "[[cell]] tables beside a [cells] population"),
    ("cells_hematocrit_zero", drop("orientation =", drop("centre_x = 6", drop("centre_y =", CELL))) +
     "\n[cells]\nhematocrit = 0.0\n", "cells.hematocrit", "hematocrit 0"),
    ("cell_unknown_key", cells("centre = [6.0e-6, 5.0e-6]\nstifness_scale = 2.0"), "cell[0].stifness_scale",
     "a misspelt [[cell]] key"),
]


def main():
    for old in HERE.glob("*.toml"):
        old.unlink()
    for name, text in OUTLINES.items():
        (HERE / name).write_text(text)
    rows = ["# file\texit_code\tmessage_substring\tfault"]
    names = set()
    for name, text, expect, fault in CASES:
        assert name not in names, name
        names.add(name)
        data = text if isinstance(text, bytes) else text.encode()
        (HERE / f"{name}.toml").write_bytes(data)
        rows.append(f"{name}.toml\t2\t{expect}\t{fault}")
    (HERE / "expected.tsv").write_text("\n".join(rows) + "\n")
    print(f"wrote {len(CASES)} cases to {HERE}")


if __name__ == "__main__":
    main()
