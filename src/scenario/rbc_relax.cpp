#include "scenario/rbc_relax.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "io/csv_writer.hpp"
#include "io/json_writer.hpp"
#include "io/run_dir.hpp"
#include "io/vtk_writer.hpp"
#include "membrane/relax.hpp"
#include "membrane/ring_energy.hpp"
#include "membrane/ring_shape.hpp"

namespace rbcsph::scenario {

namespace {

/// Largest particle count accepted (a guard against typos; 88 is the paper's).
constexpr long long kMaxParticles = 100000;
/// Default end of the dynamics, in units of the bending time mu R0^3/kappa: the paper's cell
/// settles after about one such time (0.15 s), three leave a clear plateau as in Figure 3.
constexpr Real kAutoTimeEndInBendingTimes = 3;
/// Default largest step of the dynamics: the end time over this many steps.
constexpr Real kAutoStepsToEnd = 500;
/// Energy band for the settling time (Figure 3): within 0.1 % and 1 % of the final energy.
constexpr Real kSettleFine = 1e-3;
constexpr Real kSettleCoarse = 1e-2;
/// Metres to micrometres, for the one-line report.
constexpr Real kMicrometresPerMetre = 1e6;

}  // namespace

RelaxCase readRelaxCase(io::Config& cfg) {
    RelaxCase c;
    c.particles = static_cast<int>(cfg.integer("membrane.particles", c.particles, 3, kMaxParticles));
    c.radius = cfg.real("membrane.radius", c.radius, io::Bounds::positive());
    c.areaFraction = cfg.real("membrane.area_fraction", c.areaFraction, io::Bounds::positive());
    if (c.areaFraction > 1)
        cfg.fail("membrane.area_fraction",
                 "the target area se = area_fraction * pi * radius^2 must not exceed the initial "
                 "circle's area (expected 0 < area_fraction <= 1)");
    c.preset = cfg.string("membrane.preset", c.preset, membrane::presetNames());
    c.stiffness = membrane::presetByName(c.preset);
    if (auto v = cfg.realOrAuto("membrane.kl", std::nullopt, io::Bounds::positive())) c.stiffness.kl = *v;
    if (auto v = cfg.realOrAuto("membrane.kb", std::nullopt, io::Bounds::positive())) c.stiffness.kb = *v;
    if (auto v = cfg.realOrAuto("membrane.ks", std::nullopt, io::Bounds::positive())) c.stiffness.ks = *v;
    c.params = membrane::makeParams(c.stiffness, c.particles, c.radius, c.areaFraction);

    c.method = cfg.string("relax.method", c.method, {"minimise", "dynamics"});
    c.forceTolerance = cfg.real("relax.force_tolerance", c.forceTolerance, io::Bounds::positive());
    constexpr Real kMaxPerturbation = 0.5;  // beyond this the start ring can self-intersect
    c.perturbation = cfg.real("relax.perturbation", c.perturbation,
                              io::Bounds{0.0, kMaxPerturbation, false, true});
    c.perturbationMode = static_cast<int>(
        cfg.integer("relax.perturbation_mode", c.perturbationMode, 0, c.particles / 2));
    c.minimumCheckAmplitude = cfg.real("relax.minimum_check_amplitude", c.minimumCheckAmplitude,
                                       io::Bounds{0.0, kMaxPerturbation, true, true});
    c.seed = static_cast<std::uint64_t>(
        cfg.integer("relax.seed", static_cast<long long>(c.seed), 0, std::numeric_limits<long long>::max()));
    c.viscosity = cfg.real("relax.viscosity", c.viscosity, io::Bounds::positive());
    c.frictionMode = static_cast<int>(cfg.integer("relax.friction_mode", c.frictionMode, 1, c.particles / 2));
    const Real bendingTime = c.viscosity * c.radius * c.radius * c.radius / c.params.bendingRigidity();
    c.timeEnd = cfg.realOrAuto("relax.time_end", std::nullopt, io::Bounds::positive())
                    .value_or(kAutoTimeEndInBendingTimes * bendingTime);
    c.maxStep = cfg.realOrAuto("relax.max_step", std::nullopt, io::Bounds::positive())
                    .value_or(c.timeEnd / kAutoStepsToEnd);
    constexpr Real kMaxGrowth = 2;
    c.stepGrowth = cfg.real("relax.step_growth", c.stepGrowth, io::Bounds::closed(1.0, kMaxGrowth));
    c.plots = cfg.boolean("output.plots", c.plots);
    cfg.finish();
    return c;
}

namespace {

io::Json metricsJson(const membrane::ShapeMetrics& m) {
    io::Json j;
    j.set("length_m", m.length)
        .set("rim_thickness_m", m.rimThickness)
        .set("rim_thickness_a_m", m.rimThicknessA)
        .set("rim_thickness_b_m", m.rimThicknessB)
        .set("centre_thickness_m", m.centreThickness)
        .set("area_m2", m.area)
        .set("perimeter_m", m.perimeter)
        .set("reduced_area", m.reducedArea);
    return j;
}

io::Json energiesJson(const membrane::Energies& e) {
    io::Json j;
    j.set("stretch_J_per_m", e.stretch)
        .set("bend_J_per_m", e.bend)
        .set("area_J_per_m", e.area)
        .set("total_J_per_m", e.total())
        .set("clamped_angles", e.clampedAngles);
    return j;
}

void writeEnergyCsv(const std::filesystem::path& file, const membrane::RelaxResult& r, bool time) {
    io::CsvWriter w(file, {{time ? "time" : "iteration", time ? "s" : "1"},
                           {"stretch_energy", "J/m"},
                           {"bend_energy", "J/m"},
                           {"area_energy", "J/m"},
                           {"total_energy", "J/m"},
                           {"max_force", "N/m"}});
    for (const auto& s : r.history)
        w.row({s.at, s.energies.stretch, s.energies.bend, s.energies.area, s.energies.total(),
               s.maxForce});
    w.flush();
}

void makeFigures(const std::filesystem::path& outDir, const RelaxRunOptions& o) {
    const std::filesystem::path script = o.scriptsDir / "plot_relax.py";
    if (!std::filesystem::exists(script)) {
        std::fprintf(stderr, "rbcsph: warning: %s not found; no figures made\n", script.c_str());
        return;
    }
    if (!std::filesystem::exists(o.python)) {
        std::fprintf(stderr, "rbcsph: warning: %s not found; no figures made\n", o.python.c_str());
        return;
    }
    const std::string cmd = "'" + o.python + "' '" + script.string() + "' '" + outDir.string() + "'";
    const int rc = std::system(cmd.c_str());
    if (rc != 0)
        std::fprintf(stderr,
                     "rbcsph: warning: figure script failed (%s, status %d; is matplotlib "
                     "installed for %s?); the data files are complete\n",
                     cmd.c_str(), rc, o.python.c_str());
}

}  // namespace

int runRelaxCase(const RelaxCase& c, const io::Config& cfg, const RelaxRunOptions& o) {
    namespace mb = membrane;
    const auto t0 = std::chrono::steady_clock::now();
    const mb::MembraneParams& p = c.params;

    // 1. Start: the circle with the symmetry-breaking mode (a perfect circle stalls on a saddle).
    std::vector<Vec2> start = mb::makeCircle(c.particles, c.radius);
    mb::perturbMode(start, c.perturbationMode, c.perturbation);

    // 2. Relax.
    const bool dynamics = c.method == "dynamics";
    const Real friction = mb::membraneFriction(c.viscosity, p.l0, c.radius, c.frictionMode);
    const mb::TimeScales ts = mb::timeScales(p, c.particles, c.radius, c.viscosity, friction);
    mb::RelaxResult r;
    if (dynamics) {
        mb::DynamicsOptions d;
        d.friction = friction;
        d.timeEnd = c.timeEnd;
        d.firstStep = std::min(ts.stiffest, c.maxStep);
        d.maxStep = c.maxStep;
        d.stepGrowth = c.stepGrowth;
        r = mb::relaxDynamics(start, p, d, c.forceTolerance);
    } else {
        mb::MinimiseOptions m;
        m.forceTolerance = c.forceTolerance;
        r = mb::minimiseEnergy(start, p, m);
    }
    const std::vector<Vec2> shape = mb::alignShape(r.ring, false, Vec2{});

    // 3. A minimum, not a saddle: perturb at random, re-minimise, compare.
    mb::MinimiseOptions mo;
    mo.forceTolerance = c.forceTolerance;
    const mb::MinimumCheck mc = mb::checkMinimum(shape, p, c.minimumCheckAmplitude * p.l0, c.seed, mo);
    const mb::ShapeMetrics m = mb::measureShape(shape);
    const mb::ShapeMetrics ef = mb::measureShape(mb::makeEvansFungSection(4000));
    const Real wall = std::chrono::duration<Real>(std::chrono::steady_clock::now() - t0).count();

    // 4. Write (the case was fully validated by readRelaxCase before we got here).
    io::prepareOutputDir(o.outDir, o.overwrite);
    io::writeFileAtomic(o.outDir / "config.resolved.toml", cfg.resolvedToml());
    io::buildInfoJson(1, o.commandLine).write(o.outDir / "run.json");
    {
        io::CsvWriter w(o.outDir / "shape.csv", {{"x", "m"}, {"y", "m"}});
        for (const Vec2& v : shape) w.row({v.x, v.y});
        w.flush();
    }
    writeEnergyCsv(o.outDir / "energy.csv", r, dynamics);
    io::writePolylineVtp(o.outDir / "shape.vtp", shape, true);

    const Real circleArea = std::numbers::pi * c.radius * c.radius;
    io::Json params;
    params.set("preset", c.preset)
        .set("particles", c.particles)
        .set("radius_m", c.radius)
        .set("kl_J_per_m", p.kl)
        .set("kb_J_per_m", p.kb)
        .set("ks_J_per_m", p.ks)
        .set("l0_m", p.l0)
        .set("se_m2", p.se)
        .set("bending_rigidity_J", p.bendingRigidity())
        .set("stretch_modulus_N_per_m", p.stretchModulus());
    io::Json conv;
    conv.set("converged", r.converged)
        .set("max_force_N_per_m", r.maxForce)
        .set("rms_force_N_per_m", r.rmsForce)
        .set("force_scale_N_per_m", mb::forceScale(p))
        .set("force_tolerance", c.forceTolerance)
        .set("evaluations", r.evaluations)
        .set(dynamics ? "steps" : "restarts", r.restarts)
        .set("unconverged_step_solves", r.unconvergedSolves);
    io::Json minimum;
    minimum.set("amplitude_m", c.minimumCheckAmplitude * p.l0)
        .set("seed", static_cast<long long>(c.seed))
        .set("energy_before_J_per_m", mc.energyBefore)
        .set("energy_after_J_per_m", mc.energyAfter)
        .set("relative_change", mc.relativeChange)
        .set("max_displacement_m", mc.maxDisplacement)
        .set("converged", mc.converged);
    io::Json shapeJson = metricsJson(m);
    shapeJson.set("area_over_se_minus_1", m.area / p.se - 1)
        .set("perimeter_over_2piR0_minus_1", m.perimeter / (2 * std::numbers::pi * c.radius) - 1)
        .set("rim_asymmetry", (m.rimThicknessA - m.rimThicknessB) / m.rimThickness);
    io::Json evans;
    evans.set("source", "Evans & Fung 1972 (REFERENCES.md section 4)")
        .set("published", io::Json()
                              .set("diameter_m", mb::EvansFung::diameter)
                              .set("rim_thickness_m", mb::EvansFung::rimThickness)
                              .set("centre_thickness_m", mb::EvansFung::centreThickness)
                              .set("area_m2", mb::EvansFung::sectionArea)
                              .set("perimeter_m", mb::EvansFung::sectionPerimeter))
        .set("formula_section", metricsJson(ef))
        .set("c0", mb::EvansFung::c0)
        .set("c2", mb::EvansFung::c2)
        .set("c4", mb::EvansFung::c4);
    io::Json summary;
    summary.set("case", "rbc_relax")
        .set("method", c.method)
        .set("membrane", std::move(params))
        .set("initial_circle", io::Json()
                                   .set("radius_m", c.radius)
                                   .set("area_m2", circleArea)
                                   .set("perturbation", c.perturbation)
                                   .set("perturbation_mode", c.perturbationMode))
        .set("convergence", std::move(conv))
        .set("energies", energiesJson(r.energies))
        .set("shape", std::move(shapeJson))
        .set("minimum_check", std::move(minimum))
        .set("evans_fung", std::move(evans))
        .set("wall_time_s", wall);
    if (dynamics) {
        summary.set("dynamics", io::Json()
                                    .set("viscosity_Pa_s", c.viscosity)
                                    .set("friction_mode", c.frictionMode)
                                    .set("friction_Pa_s", friction)
                                    .set("stiffest_time_s", ts.stiffest)
                                    .set("bending_time_s", ts.bending)
                                    .set("time_end_s", c.timeEnd)
                                    .set("max_step_s", c.maxStep)
                                    .set("settling_time_0p1pct_s", mb::settlingTime(r.history, kSettleFine))
                                    .set("settling_time_1pct_s", mb::settlingTime(r.history, kSettleCoarse)));
    }
    summary.write(o.outDir / "summary.json");

    if (c.plots && !o.scriptsDir.empty()) makeFigures(o.outDir, o);

    std::printf("relax (%s, %s, N = %d): E = %.6g J/m, max |F| = %.3g N/m (tolerance %.3g), "
                "length %.4g um, rim %.4g um, centre %.4g um, area/se - 1 = %.2g; %.2f s\n",
                c.method.c_str(), c.preset.c_str(), c.particles, r.energies.total(), r.maxForce,
                c.forceTolerance * mb::forceScale(p), m.length * kMicrometresPerMetre, m.rimThickness * kMicrometresPerMetre,
                m.centreThickness * kMicrometresPerMetre, m.area / p.se - 1, wall);
    if (!r.converged) {
        const std::string what = "relax: max |F| = " + std::to_string(r.maxForce) +
                                 " N/m is above the tolerance " +
                                 std::to_string(c.forceTolerance * mb::forceScale(p)) + " N/m" +
                                 (dynamics ? " at time_end (raise relax.time_end)" : "") +
                                 "; outputs written to " + o.outDir.string();
        throw InstabilityError(what);
    }
    return kExitOk;
}

}  // namespace rbcsph::scenario
