#include "scenario/cell_case.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "analysis/cell_metrics.hpp"
#include "core/error.hpp"
#include "core/polygon.hpp"
#include "coupling/membrane_force.hpp"
#include "io/run_dir.hpp"
#include "membrane/relax.hpp"
#include "membrane/ring_energy.hpp"
#include "membrane/ring_shape.hpp"
#include "scenario/run_output.hpp"

namespace rbcsph::scenario {

namespace fs = std::filesystem;

namespace {
/// The density variation the membrane's pressure jump may cause (the sound speed's membrane
/// term, docs/equations.md section 9): half of Morris' 1 %, because the jump is the largest
/// pressure of the field, not its scale, and the thresholds of issue 17 hold the 99th
/// percentile of the deviation to 1 % (measured: at 1 % the cytoplasm's reached 0.95 %).
constexpr Real kMembraneDensityVariation = 0.005;

void readCellKeys(io::Config& cfg, const ChannelCase& ch, CellCase& c);
CellCase checkCellCase(const io::Config& cfg, CellCase& c);
}  // namespace

CellCase parseCellCase(io::Config& cfg) {
    CellCase c;
    // A cell case shifts its fluid by default (issue 17; "none" is the paper's plain scheme).
    c.channel = parseChannelCase(cfg, [&](const ChannelCase& ch) { readCellKeys(cfg, ch, c); }, "shifting");
    return checkCellCase(cfg, c);
}

namespace {
void readCellKeys(io::Config& cfg, const ChannelCase& ch, CellCase& c) {
    using io::Bounds;
    c.cytoplasmDensity = cfg.real("cytoplasm.density", 1050.0, Bounds::positive());
    c.cytoplasmViscosity = cfg.real("cytoplasm.viscosity", 1e-3, Bounds::positive());
    c.preset = cfg.string("membrane.preset", "section-2.1", membrane::presetNames());
    c.particles = static_cast<int>(cfg.integer("membrane.particles", membrane::kPaperParticles, 3, 100000));
    c.radius = cfg.real("membrane.radius", membrane::kPaperRadius, Bounds::positive());
    c.areaFraction = cfg.real("membrane.area_fraction", membrane::kPaperAreaFraction, {0.0, 1.0, true, false});
    c.membraneDensity = cfg.real("membrane.density", 1098.0, Bounds::positive());
    c.membraneViscosity = cfg.real("membrane.viscosity", 1e-3, Bounds::positive());
    c.shape = cfg.string("membrane.shape", "relax");
    c.orientation = cfg.string("membrane.orientation", "across", {"across", "along"});
    c.centreX = cfg.real("membrane.centre_x", 0.5 * ch.length, Bounds::closed(0.0, ch.length));
    c.centreY = cfg.real("membrane.centre_y", 0.5 * ch.width, Bounds::closed(0.0, ch.width));
    c.clearanceOverDx = cfg.real("membrane.clearance_over_dx", 0.75, Bounds::closed(0.0, 2.0));
    const auto rep = cfg.realOrAuto("membrane.repulsion", std::nullopt, Bounds::nonNegative());
    c.repulsionAuto = !rep.has_value();
    c.repulsionStrength = rep.value_or(0.0);
    c.repulsionCutoffOverDx = cfg.real("membrane.repulsion_cutoff_over_dx", 0.75, {0.0, 2.0, true, false});
    c.drivenPhases = cfg.stringList("drive.phases", {"plasma"}, {"plasma", "cytoplasm", "membrane"});
    c.cellInterval = cfg.real("output.cell_interval", ch.outputInterval / 10, Bounds::positive());
}

CellCase checkCellCase(const io::Config& cfg, CellCase& c) {
    const auto& ch = c.channel;
    if (c.shape != "relax" && !fs::exists(c.shape))
        cfg.fail("membrane.shape", "expected \"relax\" or an existing shape.csv file");
    c.params = membrane::makeParams(membrane::presetByName(c.preset), c.particles, c.radius, c.areaFraction);
    // The cell must fit: its diameter at rest is about 2.7 R0 (7.6 um for R0 = 2.8 um).
    const Real extent = 2.0 * c.radius * 1.4;
    if (c.orientation == "across" && extent > ch.width)
        cfg.fail("domain.width", "too narrow for a cell of membrane.radius " + std::to_string(c.radius) +
                                     " m placed across the channel (needs > " + std::to_string(extent) + " m)");
    if (extent > ch.length)
        cfg.fail("domain.length", "shorter than the cell (needs > " + std::to_string(extent) + " m)");
    const Real ratio = ch.outputInterval / c.cellInterval;
    if (ratio < 1 - 1e-9 || std::fabs(ratio - std::round(ratio)) > 1e-6 * ratio)
        cfg.fail("output.cell_interval", "must divide output.interval a whole number of times");
    return c;
}
}  // namespace

Real maxRingCurvature(const std::vector<Vec2>& ring) {
    const std::size_t n = ring.size();
    Real best = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 p = ring[(i + n - 1) % n], q = ring[i], r = ring[(i + 1) % n];
        const Real ax = q.x - p.x, ay = q.y - p.y, bx = r.x - q.x, by = r.y - q.y;
        const Real la = std::hypot(ax, ay), lb = std::hypot(bx, by);
        const Real turn = std::fabs(std::atan2(ax * by - ay * bx, ax * bx + ay * by));
        best = std::max(best, turn / (0.5 * (la + lb)));
    }
    return best;
}

BuiltCell buildCell(const CellCase& c) {
    BuiltCell out;
    out.base = buildChannel(c.channel);
    auto& b = out.base;
    auto& p = b.params;
    const Real dx = c.channel.spacing;

    // Rest shape, then placed (paper section 3.1: major axis vertical; 3.2: horizontal).
    std::vector<Vec2> shape = c.shape == "relax" ? membrane::makeRestShape(c.params, c.particles, c.radius).ring
                                                 : membrane::loadShape(c.shape);
    if (static_cast<int>(shape.size()) != c.particles)
        throw UserError(c.shape + ": has " + std::to_string(shape.size()) + " points but membrane.particles = " +
                        std::to_string(c.particles));
    std::vector<Vec2> ring = membrane::alignShape(shape, c.orientation == "across", {c.centreX, c.centreY});
    if (membrane::signedArea(ring) < 0) std::reverse(ring.begin() + 1, ring.end());  // counter-clockwise
    out.membraneArea = membrane::signedArea(ring);
    for (const auto& r : ring)
        if (r.y < dx || r.y > c.channel.width - dx)
            throw UserError("membrane.centre_y: the cell would touch a wall (keep it at least one spacing away)");

    // Lattice: sites inside the ring become cytoplasm, sites too close to it are removed.
    const Real clearance = c.clearanceOverDx * dx;
    const Box& box = p.box;
    ParticleSet fluid = std::move(b.particles);
    ParticleSet ps;
    ps.reserve(fluid.size() + ring.size());
    std::int64_t id = 0;
    const Real mMembrane = c.membraneDensity * dx * dx;
    for (const auto& r : ring) {
        ParticleInit pi;
        pi.r = {box.wrapX(r.x), r.y};
        pi.rho = c.membraneDensity;
        pi.mass = mMembrane;
        pi.rho0 = c.membraneDensity;
        pi.mu = c.membraneViscosity;
        pi.phase = Phase::Membrane;
        pi.cell = 0;
        pi.id = id++;
        ps.add(pi);
    }
    out.membraneCount = ring.size();
    const std::span<const Vec2> poly(ring);
    for (std::size_t i = 0; i < fluid.size(); ++i) {
        ParticleInit pi;
        pi.r = fluid.pos(i);
        pi.v = fluid.vel(i);
        pi.rho = fluid.rho[i];
        pi.mass = fluid.mass[i];
        pi.rho0 = fluid.rho0[i];
        pi.mu = fluid.mu[i];
        pi.phase = fluid.phaseOf(i);
        if (pi.phase != Phase::Wall) {
            // Nearest periodic image of the site relative to the cell centre.
            const Vec2 q{c.centreX + box.wrapDx(pi.r.x - c.centreX), pi.r.y};
            if (distanceToPolygon(poly, q) < clearance) { ++out.removed; continue; }
            if (insidePolygon(poly, q)) {
                pi.phase = Phase::Cytoplasm;
                pi.cell = 0;
                pi.rho = c.cytoplasmDensity;
                pi.rho0 = c.cytoplasmDensity;
                pi.mu = c.cytoplasmViscosity;
                pi.mass = c.cytoplasmDensity * dx * dx;
                ++out.cytoplasmCount;
            } else {
                ++out.plasmaCount;
            }
        } else {
            ++out.wallCount;
        }
        pi.id = id++;
        ps.add(pi);
    }
    b.particles = std::move(ps);
    out.filledArea = static_cast<Real>(out.cytoplasmCount) * dx * dx;

    // Materials: each particle carries its own reference density (REFERENCES.md section 1) and
    // viscosity, set above.

    // Drive: the body force acts on the listed phases (the paper: on the plasma).
    const Vec2 g{c.channel.bodyForce, 0.0};
    p.bodyForce = {};
    for (const auto& name : c.drivenPhases) {
        const Phase which = name == "plasma" ? Phase::Plasma : name == "cytoplasm" ? Phase::Cytoplasm : Phase::Membrane;
        p.bodyForce[static_cast<std::size_t>(which)] = g;
    }

    // Sound speed "auto": Morris 1997 from the flow (buildChannel), or more where the membrane's
    // pressure jump needs it (docs/equations.md section 9): the cell-free flow's wall shear
    // stress tau (Couette mu dU/W, Poiseuille rho F W/2) over half the cell, a, is the
    // membrane's tension, T = tau a, and T kappa_max its Laplace jump.
    {
        Real far = 0;
        for (const auto& r : ring)
            for (const auto& s : ring) far = std::max(far, std::hypot(r.x - s.x, r.y - s.y));
        out.halfLength = 0.5 * far;
        out.maxCurvature = maxRingCurvature(ring);
        const ChannelCase& ch = c.channel;
        out.flowStress = std::max(ch.viscosity * std::fabs(ch.topVelocity - ch.bottomVelocity) / ch.width,
                                  ch.density * std::fabs(ch.bodyForce) * ch.width / 2);
        out.pressureJump = integrate::membranePressureJump(out.flowStress, out.halfLength, out.maxCurvature);
        const Real rhoMin = std::min({ch.density, c.cytoplasmDensity, c.membraneDensity});
        out.soundSpeedFlow = b.soundSpeed;
        out.soundSpeedMembrane = integrate::soundSpeedForPressure(out.pressureJump, rhoMin, kMembraneDensityVariation);
        if (b.soundSpeedAuto) {
            b.soundSpeed = std::max(out.soundSpeedFlow, out.soundSpeedMembrane);
            p.fluid.eos.c = b.soundSpeed;
        }
    }

    // Repulsion (Monaghan 1994, the paper's Lennard-Jones barrier): fluid <-> membrane on both
    // sides, plasma <-> cytoplasm, and everything <-> walls at the walls' strength.
    const Real D = c.repulsionAuto ? b.soundSpeed * b.soundSpeed : c.repulsionStrength;
    const sph::RepulsionMonaghan1994 rm{D, c.repulsionCutoffOverDx * dx};
    // The law is an acceleration; between phases of different masses it is weighted so that
    // each pair force is equal and opposite.
    const Real mPlasma = c.channel.density * dx * dx, mCyto = c.cytoplasmDensity * dx * dx;
    p.fluid.setRepulsionConservingMomentum(Phase::Plasma, Phase::Membrane, rm, mPlasma, mMembrane);
    p.fluid.setRepulsionConservingMomentum(Phase::Cytoplasm, Phase::Membrane, rm, mCyto, mMembrane);
    p.fluid.setRepulsionConservingMomentum(Phase::Plasma, Phase::Cytoplasm, rm, mPlasma, mCyto);
    const sph::RepulsionMonaghan1994 rw{c.channel.wallRepulsion, dx};
    for (Phase f : {Phase::Plasma, Phase::Cytoplasm, Phase::Membrane}) p.fluid.setRepulsion(f, Phase::Wall, rw);

    // Time step: the membrane springs add their own limit.
    const Real nuMax = std::max({c.channel.viscosity / c.channel.density, c.cytoplasmViscosity / c.cytoplasmDensity,
                                 c.membraneViscosity / c.membraneDensity});
    b.limits = integrate::timeStepLimits(p.fluid.h, b.soundSpeed, nuMax, std::fabs(c.channel.bodyForce));
    out.membraneTimeStep =
        0.5 / std::sqrt(coupling::membraneStiffnessMax(c.params, ring.size()) / mMembrane);
    if (c.channel.dt) {
        p.dt = *c.channel.dt;
        b.dtChoice = "given";
    } else {
        const Real limit = std::min(b.limits.smallest(), out.membraneTimeStep);
        const Real target = c.channel.dtSafety * limit;
        // The largest step within the limits that divides the sampling interval exactly.
        p.dt = c.cellInterval / std::ceil(c.cellInterval / target - 1e-9);
        b.dtChoice = std::string("auto (") + (out.membraneTimeStep < b.limits.smallest() ? "membrane" : b.limits.limiting()) +
                     " limit)";
    }
    return out;
}

CellSimulation makeCellSimulation(const CellCase& c, const BuiltCell& bc, ParticleSet particles) {
    CellSimulation cs;
    cs.sim = std::make_unique<sim::Simulation>(bc.base.params, std::move(particles));
    auto force = std::make_unique<coupling::MembraneForce>(c.params, 0, bc.membraneCount);
    cs.membrane = force.get();
    cs.sim->addForceTerm(std::move(force));
    return cs;
}

namespace {

std::vector<Real> cellRow(Real t, const analysis::CellMetrics& m, const membrane::Energies& e) {
    return {t,
            m.centroid.x,
            m.centroid.y,
            m.velocity.x,
            m.velocity.y,
            m.area,
            m.perimeter,
            m.length,
            m.width,
            m.inclination,
            m.taggedMaterialAngle,
            m.taggedPolarAngle,
            m.deformationIndex,
            m.rearDepth,
            m.frontDepth,
            m.symmetryError,
            static_cast<Real>(m.wrongSide),
            m.cytoplasmRotation,
            m.membraneRotation,
            e.stretch,
            e.bend,
            e.area,
            e.total()};
}

/// Least-squares slope of y(t) (unit of y per s).
Real slope(const std::vector<Real>& t, const std::vector<Real>& y) {
    const auto n = static_cast<Real>(t.size());
    if (t.size() < 2) return 0;
    Real st = 0, sy = 0, stt = 0, sty = 0;
    for (std::size_t k = 0; k < t.size(); ++k) { st += t[k]; sy += y[k]; stt += t[k] * t[k]; sty += t[k] * y[k]; }
    const Real den = n * stt - st * st;
    return den != 0 ? (n * sty - st * sy) / den : 0.0;
}

Real mean(const std::vector<Real>& v) {
    Real s = 0;
    for (Real x : v) s += x;
    return v.empty() ? 0 : s / static_cast<Real>(v.size());
}
Real stddev(const std::vector<Real>& v) {
    const Real m = mean(v);
    Real s = 0;
    for (Real x : v) s += (x - m) * (x - m);
    return v.size() > 1 ? std::sqrt(s / static_cast<Real>(v.size() - 1)) : 0.0;
}

/// Columns of cell.csv (cellRow + the two plasma speeds).
enum CellCol : std::size_t {
    kTime, kX, kY, kVx, kVy, kArea, kPerimeter, kLength, kWidth, kIncl, kPhi, kPolar, kDI, kRear, kFront, kSym,
    kWrong, kCyto, kMem, kEl, kEb, kEs, kE, kPlasmaMean, kPlasmaMax
};

/// Headline metrics (summary.json) from the rows of cell.csv; time averages over the second
/// half of the run (the settled part).
io::Json cellSummary(const CellCase& c, const BuiltCell& bc, const sim::Simulation& s,
                     const std::vector<std::vector<Real>>& rows) {
    const std::size_t half = rows.size() / 2;
    auto col = [&](CellCol k, std::size_t from) {
        std::vector<Real> v;
        for (std::size_t r = from; r < rows.size(); ++r) v.push_back(rows[r][k]);
        return v;
    };
    Real phiUnwrapped = 0, areaDev = 0, maxWrong = 0;
    std::vector<Real> phi, tt;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        areaDev = std::max(areaDev, std::fabs(rows[k][kArea] / rows.front()[kArea] - 1.0));
        maxWrong = std::max(maxWrong, rows[k][kWrong]);
        if (k > 0) {  // unwrap the material angle
            Real d = rows[k][kPhi] - rows[k - 1][kPhi];
            d -= 2 * std::numbers::pi * std::round(d / (2 * std::numbers::pi));
            phiUnwrapped += d;
        }
        if (k >= half) { tt.push_back(rows[k][kTime]); phi.push_back(phiUnwrapped); }
    }
    const auto& last = rows.back();
    const Real nu = c.channel.viscosity / c.channel.density;
    const Real W = c.channel.width;
    const Real shearRate = (c.channel.topVelocity - c.channel.bottomVelocity) / W;
    const Real a1 = 0.5 * last[kLength], a2 = 0.5 * last[kWidth];
    const Real ttRate = slope(tt, phi);                              // rad/s, material angle
    const Real ksRate = -shearRate * a1 * a2 / (a1 * a1 + a2 * a2);  // Keller-Skalak; clockwise < 0
    io::Json j;
    j.set("status", "ok")
        .set("case", "cell")
        .set("preset", c.preset)
        .set("particles", static_cast<long long>(s.particles().size()))
        .set("membrane_particles", static_cast<long long>(bc.membraneCount))
        .set("cytoplasm_particles", static_cast<long long>(bc.cytoplasmCount))
        .set("plasma_particles", static_cast<long long>(bc.plasmaCount))
        .set("wall_particles", static_cast<long long>(bc.wallCount))
        .set("cleared_sites", static_cast<long long>(bc.removed))
        .set("cytoplasm_filled_area_m2", bc.filledArea)
        .set("membrane_enclosed_area_m2", bc.membraneArea)
        .set("sound_speed_m_per_s", bc.base.soundSpeed)
        .set("sound_speed_choice", bc.base.soundSpeedAuto ? "auto" : "given")
        .set("sound_speed_flow_m_per_s", bc.soundSpeedFlow)
        .set("sound_speed_membrane_m_per_s", bc.soundSpeedMembrane)
        .set("membrane_pressure_jump_Pa", bc.pressureJump)
        .set("flow_stress_Pa", bc.flowStress)
        .set("cell_half_length_m", bc.halfLength)
        .set("membrane_max_curvature_per_m", bc.maxCurvature)
        .set("regularisation", c.channel.regularisation)
        .set("shifts_capped", s.shiftsCapped())
        .set("volume_density_offset_total_kg_per_m3", s.volumeDensityOffsetTotal())
        .set("dt_s", s.dt())
        .set("dt_choice", bc.base.dtChoice)
        .set("membrane_time_step_limit_s", bc.membraneTimeStep)
        .set("max_wrong_side", static_cast<long long>(maxWrong))
        .set("max_area_change", areaDev)
        .set("final_length_m", last[kLength])
        .set("final_width_m", last[kWidth])
        .set("final_deformation_index", last[kDI])
        .set("final_inclination_rad", last[kIncl])
        .set("final_rear_depth_m", last[kRear])
        .set("final_front_depth_m", last[kFront])
        .set("initial_rear_depth_m", rows.front()[kRear])
        .set("final_symmetry_error", last[kSym])
        .set("final_centroid_y_offset_m", last[kY] - 0.5 * W)
        .set("cell_velocity_x_m_per_s", mean(col(kVx, half)))
        .set("plasma_mean_vx_m_per_s", mean(col(kPlasmaMean, half)))
        .set("plasma_max_vx_m_per_s", mean(col(kPlasmaMax, half)))
        .set("plasma_max_speed_no_cell_m_per_s", c.channel.bodyForce * W * W / (8 * nu))
        .set("plasma_mean_speed_no_cell_m_per_s", c.channel.bodyForce * W * W / (12 * nu))
        .set("inclination_mean_rad", mean(col(kIncl, half)))
        .set("inclination_std_rad", stddev(col(kIncl, half)))
        .set("shear_rate_per_s", shearRate)
        .set("tank_treading_rate_rad_per_s", ttRate)
        .set("keller_skalak_rate_rad_per_s", ksRate)
        .set("tank_treading_ratio", ksRate != 0 ? ttRate / ksRate : 0.0)
        .set("tagged_angle_advance_rad", phiUnwrapped)
        .set("cytoplasm_rotation_mean_rad_per_s", mean(col(kCyto, half)))
        .set("membrane_rotation_mean_rad_per_s", mean(col(kMem, half)));
    return j;
}

}  // namespace

int runCellCase(io::Config& cfg, const RunOptions& opt) {
    const CellCase c = parseCellCase(cfg);
    BuiltCell bc = buildCell(c);
    auto& b = bc.base;
    checkStepCount(cfg, c.channel, b.params.dt);
    const Real limit = std::min(b.limits.smallest(), bc.membraneTimeStep);

    io::Json runInfo;
    const auto resume = startRunDirectory(cfg, opt, runInfo);
    const io::Checkpoint* ck = resume ? &*resume : nullptr;

    std::fprintf(stderr,
                 "rbcsph: cell: %zu membrane, %zu cytoplasm, %zu plasma, %zu wall particles (%zu lattice sites "
                 "cleared); cytoplasm fills %.4g um^2 of the %.4g um^2 enclosed\n"
                 "rbcsph: c = %.4g m/s (%s; flow %.3g, membrane %.3g m/s for its jump tau a kappa = %.3g Pa); "
                 "regularisation %s\n"
                 "rbcsph: dt = %.4g s, %s; limits: cfl %.3g, viscous %.3g, force %.3g, membrane %.3g s\n",
                 bc.membraneCount, bc.cytoplasmCount, bc.plasmaCount, bc.wallCount, bc.removed, bc.filledArea * 1e12,
                 bc.membraneArea * 1e12, b.soundSpeed, b.soundSpeedAuto ? "auto" : "given", bc.soundSpeedFlow,
                 bc.soundSpeedMembrane, bc.pressureJump, c.channel.regularisation.c_str(), b.params.dt,
                 b.dtChoice.c_str(), b.limits.cfl, b.limits.viscous, b.limits.force, bc.membraneTimeStep);

    CellSimulation cs = makeCellSimulation(c, bc, ck ? ck->particles : std::move(b.particles));
    sim::Simulation& s = *cs.sim;
    coupling::MembraneForce* membraneForce = cs.membrane;
    if (ck) restoreSimulation(s, *ck);
    else s.initialise();

    RunOutput out(opt.out, c.channel.writeFrames, c.channel.spacing, ck);
    const std::vector<io::CsvColumn> cellColumns{{"time", "s"},
                                                 {"x", "m"},
                                                 {"y", "m"},
                                                 {"vx", "m/s"},
                                                 {"vy", "m/s"},
                                                 {"area", "m^2"},
                                                 {"perimeter", "m"},
                                                 {"length", "m"},
                                                 {"width", "m"},
                                                 {"inclination", "rad"},
                                                 {"tagged_material_angle", "rad"},
                                                 {"tagged_polar_angle", "rad"},
                                                 {"deformation_index", "1"},
                                                 {"rear_depth", "m"},
                                                 {"front_depth", "m"},
                                                 {"symmetry_error", "1"},
                                                 {"wrong_side", "1"},
                                                 {"cytoplasm_rotation", "rad/s"},
                                                 {"membrane_rotation", "rad/s"},
                                                 {"E_l", "J/m"},
                                                 {"E_b", "J/m"},
                                                 {"E_s", "J/m"},
                                                 {"E", "J/m"},
                                                 {"plasma_mean_vx", "m/s"},
                                                 {"plasma_max_vx", "m/s"}};
    const std::vector<io::CsvColumn> outlineColumns{{"time", "s"}, {"index", "1"}, {"x", "m"}, {"y", "m"}};
    io::CsvWriter cellCsv = openRunCsv(opt.out / "cell.csv", cellColumns, ck);
    io::CsvWriter outline = openRunCsv(opt.out / "membrane.csv", outlineColumns, ck);
    analysis::CellTracker tracker(0, bc.membraneCount, 0.5 * c.channel.width);
    // Every row of cell.csv, kept for the summary (and in checkpoints, so a resumed run's
    // summary is the uninterrupted run's).
    std::vector<std::vector<Real>> rows;
    if (ck) {
        const auto& flat = checkpointArray(*ck, "cell.rows");
        const std::size_t w = cellColumns.size();
        for (std::size_t k = 0; k + w <= flat.size(); k += w) rows.emplace_back(flat.begin() + k, flat.begin() + k + w);
        const auto& axis = checkpointArray(*ck, "cell.axis");
        tracker.setAxisDirection({axis.at(0), axis.at(1)});
        membraneForce->setClampedAnglesTotal(static_cast<long long>(checkpointArray(*ck, "cell.clamped").at(0)));
    }
    auto sample = [&] {
        const auto m = tracker.measure(s.particles(), s.params().box, s.indexOfId());
        const auto& ps = s.particles();
        Real sum = 0, vmax = -std::numeric_limits<Real>::infinity();
        std::size_t np = 0;
        for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.phaseOf(i) == Phase::Plasma) { sum += ps.vx[i]; vmax = std::max(vmax, ps.vx[i]); ++np; }
        auto row = cellRow(s.time(), m, membraneForce->energies());
        row.push_back(np ? sum / static_cast<Real>(np) : 0.0);
        row.push_back(vmax);
        cellCsv.row(row);
        cellCsv.flush();
        rows.push_back(std::move(row));
        // Guards of the cell (issue 6): no fluid on the wrong side, no self-crossing membrane.
        if (m.wrongSide > 0)
            throw InstabilityError("guard 'fluid crossed the membrane' at step " + std::to_string(s.stepCount()) +
                                   ", t = " + std::to_string(s.time()) + " s: " + std::to_string(m.wrongSide) +
                                   " fluid particles on the wrong side; reduce time.dt or raise membrane.repulsion");
        if (const auto crossing = membrane::firstSelfIntersection(tracker.ring()))
            throw InstabilityError("guard 'membrane self-intersection' at step " + std::to_string(s.stepCount()) +
                                   ", t = " + std::to_string(s.time()) + " s: springs " +
                                   std::to_string(crossing->first) + " and " + std::to_string(crossing->second) +
                                   " (membrane particle ids) cross");
    };
    TimeLoop loop;
    loop.endTime = c.channel.endTime;
    loop.frameInterval = c.channel.outputInterval;
    loop.sampleInterval = c.cellInterval;
    loop.checkpointInterval = c.channel.checkpointInterval;
    loop.onSample = sample;
    loop.onFrame = [&] {
        out.frame(s);
        std::vector<Vec2> ring;
        gatherRing(s.particles(), s.params().box, s.indexOfId(), 0, bc.membraneCount, ring);
        for (std::size_t k = 0; k < ring.size(); ++k)
            outline.row({s.time(), static_cast<Real>(k), ring[k].x, ring[k].y});
        outline.flush();
    };
    loop.saveState = [&](io::Checkpoint& state) {
        out.save(state);
        std::vector<Real> flat;
        for (const auto& r : rows) flat.insert(flat.end(), r.begin(), r.end());
        state.extra["cell.rows"] = std::move(flat);
        const Vec2 axis = tracker.axisDirection();
        state.extra["cell.axis"] = {axis.x, axis.y};
        state.extra["cell.clamped"] = {static_cast<Real>(membraneForce->clampedAnglesTotal())};
    };
    if (!ck)
        guardTimeStep(b.params.dt, limit, bc.membraneTimeStep < b.limits.smallest() ? "membrane" : b.limits.limiting(),
                      c.channel.checkStability, out, s);
    const double wall = runTimeLoop(s, loop, opt, ck);

    io::Json summary = cellSummary(c, bc, s, rows);
    summary.set("clamped_bend_angles", membraneForce->clampedAnglesTotal())
        .set("final_energy_J_per_m", membraneForce->energies().total())
        .set("discretisation", out.discretisationJson())
        .set("timing", timingJson(s, wall, s.stepCount()).set("discretisation_seconds", out.discretisationSeconds()));
    summary.write(opt.out / "summary.json");
    runInfo.set("end_time", io::utcNow());
    runInfo.write(opt.out / "run.json");
    std::fprintf(stderr, "rbcsph: done in %.1f s; summary in %s\n", wall, (opt.out / "summary.json").c_str());
    if (opt.plots) runPlotScript(opt.scriptsDir, "plot_cell.py", opt.out);
    return kExitOk;
}

}  // namespace rbcsph::scenario
