"""sim.checkpoint / Simulation.resume continue bit for bit; a run directory of the program
resumes too; an unreadable checkpoint is a clear InputError."""
import numpy as np
import pytest

from conftest import POISEUILLE, POISEUILLE_SHORT, SHEAR, SHEAR_SHORT, run_cli, sets

FIELDS = ("x", "y", "vx", "vy", "rho", "p")


def state(sim):
    p = sim.particles
    order = p.index_of_id()
    return {f: getattr(p, f)[order].copy() for f in FIELDS}


@pytest.mark.parametrize("case,overrides", [(POISEUILLE, None), (SHEAR, SHEAR_SHORT)], ids=["channel", "cell"])
def test_resume_continues_bit_for_bit(rbcsph, tmp_path, case, overrides):
    a = rbcsph.Case.from_file(case, overrides).build()
    a.step(15)
    a.checkpoint(tmp_path / "ck.bin")
    a.step(15)
    b = rbcsph.Simulation.resume(tmp_path / "ck.bin")
    assert b.step_count == 15 and b.resolved_toml() == a.resolved_toml()
    b.step(15)
    assert b.time == a.time
    sa, sb = state(a), state(b)
    for f in FIELDS:
        assert np.array_equal(sa[f], sb[f]), f


def test_a_program_run_directory_resumes(rbcsph, tmp_path):
    out = tmp_path / "run"
    run_cli("run", POISEUILLE, "--out", out, *sets(POISEUILLE_SHORT), "--no-plots")
    sim = rbcsph.Simulation.resume(out)
    assert sim.time == pytest.approx(POISEUILLE_SHORT["time.end"])
    sim.step(2)


def test_bad_checkpoints_are_input_errors(rbcsph, tmp_path):
    bad = tmp_path / "bad.bin"
    bad.write_bytes(b"not a checkpoint at all")
    with pytest.raises(rbcsph.InputError, match="not an rbcsph checkpoint"):
        rbcsph.Simulation.resume(bad)
    with pytest.raises(rbcsph.InputError, match="no checkpoint"):
        rbcsph.Simulation.resume(tmp_path / "missing.bin")


def test_write_frame(rbcsph, tmp_path):
    sim = rbcsph.Case.from_file(POISEUILLE).build()
    first = sim.write_frame(tmp_path / "f")
    sim.step(3)
    second = sim.write_frame(tmp_path / "f")
    assert first.name == "frame_000000.vtu" and second.name == "frame_000001.vtu"
    pvd = (tmp_path / "f" / "run.pvd").read_text()
    assert "frames/frame_000001.vtu" in pvd
