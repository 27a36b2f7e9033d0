/// \file runCase: the one driver. Any case: read and validate it, build its scene, start the run
/// directory, step it with the outputs of its parts, write the summary and the figures.
#include <cstdio>

#include "core/error.hpp"
#include "io/run_dir.hpp"
#include "scenario/case.hpp"
#include "scenario/run_output.hpp"
#include "scenario/scene.hpp"

namespace rbcsph::scenario {

namespace fs = std::filesystem;

namespace {
/// How the viscous term was stepped and, for the implicit step, its solves over the run.
io::Json viscousStepJson(const FluidsSpec& f, const sim::Simulation& s) {
    io::Json j;
    j.set("method", f.viscosity);
    if (!f.implicit()) return j;
    const sim::ViscousSolveTotals& t = s.viscousTotals();
    j.set("scheme", "backward Euler, Jacobi-preconditioned conjugate gradients")
        .set("tolerance", f.tolerance)
        .set("max_iterations_allowed", f.maxIterations)
        .set("solves", t.solves)
        .set("iterations_total", t.iterations)
        .set("iterations_mean", t.solves > 0 ? static_cast<Real>(t.iterations) / static_cast<Real>(t.solves) : 0.0)
        .set("iterations_max", t.maxIterations)
        .set("residual_max", t.maxResidual);
    return j;
}
}  // namespace

int runCase(const RunOptions& opt) {
    if (!opt.resume && opt.caseFile.empty())
        throw UserError("run: a case file is required (e.g. cases/poiseuille_startup.toml)");
    // Resumed: the resolved configuration of the run, every default filled in: the same case.
    const Case cs = opt.resume ? Case::fromRunDirectory(opt.out, opt.overrides) : Case::fromFile(opt.caseFile, opt.overrides);
    const CaseSpec& spec = cs.spec();
    Scene scene = buildScene(spec);
    checkStepCount(cs.config(), spec.channel, scene.params.dt);

    // Everything is validated: only now touch the file system.
    io::Json runInfo;
    const auto resume = startRunDirectory(cs.config(), opt, runInfo);
    const io::Checkpoint* ck = resume ? &*resume : nullptr;
    runInfo.set("time_viscosity", spec.fluids.viscosity);
    runInfo.write(opt.out / "run.json");
    std::fputs(describeScene(scene).c_str(), stderr);

    coupling::MembraneForces* membranes = nullptr;
    auto sim = makeSimulation(scene, ck ? ck->particles : std::move(scene.particles), &membranes);
    sim::Simulation& s = *sim;
    if (ck) restoreSimulation(s, *ck);
    else s.initialise();

    RunOutput out(opt.out, spec.channel.writeFrames, spec.channel.spacing, ck);
    auto observers = makeObservers(scene, membranes, opt.out, ck);
    TimeLoop loop;
    loop.endTime = spec.channel.endTime;
    loop.frameInterval = spec.channel.outputInterval;
    loop.sampleInterval = spec.sampleInterval();
    loop.checkpointInterval = spec.channel.checkpointInterval;
    loop.onSample = [&] {
        for (auto& o : observers) o->sample(s);
    };
    loop.onFrame = [&] {
        out.frame(s);
        for (auto& o : observers) o->frame(s);
    };
    loop.saveState = [&](io::Checkpoint& state) {
        out.save(state);
        for (const auto& o : observers) o->save(state);
    };
    if (!ck)
        guardTimeStep(scene.params.dt, scene.stableTimeStep(), scene.limiting(), spec.channel.checkStability, out, s);
    const double wall = runTimeLoop(s, loop, opt, ck);
    for (auto& o : observers) o->finish(s);

    io::Json summary;
    summary.set("status", "ok")
        .set("case", spec.kind)
        .set("particles", static_cast<long long>(s.particles().size()))
        .set("sound_speed_m_per_s", scene.soundSpeed)
        .set("dt_s", s.dt())
        .set("dt_choice", scene.dtChoice)
        .set("dt_limit", scene.limiting())
        .set("dt_limits_s", io::Json()
                                .set("cfl", scene.limits.cfl)
                                .set("viscous", scene.limits.viscous)
                                .set("force", scene.limits.force))
        .set("viscous_step", viscousStepJson(spec.fluids, s));
    if (scene.cells.empty())
        summary.set("fluid_particles_across", scene.across)
            .set("wall_layers", scene.wallLayers)
            .set("smoothing_length_m", scene.params.fluid.h);
    else
        summary.set("preset", spec.cells->cells.front().preset)
            .set("plasma_particles", static_cast<long long>(scene.count(Phase::Plasma)))
            .set("wall_particles", static_cast<long long>(scene.count(Phase::Wall)))
            .set("cleared_sites", static_cast<long long>(scene.removed))
            .set("sound_speed_choice", scene.soundSpeedAuto ? "auto" : "given")
            .set("sound_speed_flow_m_per_s", scene.cellSound.flow)
            .set("sound_speed_membrane_m_per_s", scene.cellSound.membrane)
            .set("membrane_pressure_jump_Pa", scene.cellSound.pressureJump)
            .set("flow_stress_Pa", scene.cellSound.flowStress)
            .set("cell_half_length_m", scene.cells.front().halfLength)
            .set("membrane_max_curvature_per_m", scene.cells.front().maxCurvature);
    if (spec.cells && spec.cells->population)
        summary.set("hematocrit_target", spec.cells->population->hematocrit)
            .set("hematocrit_reached", scene.hematocrit)
            .set("fluid_area_m2", scene.fluidArea)
            .set("seed", static_cast<long long>(spec.cells->population->seed));
    for (const auto& o : observers) o->summarise(s, summary);
    summary.set("regularisation", spec.channel.regularisation)
        .set("shifts_capped", s.shiftsCapped())
        .set("volume_density_offset_total_kg_per_m3", s.volumeDensityOffsetTotal())
        .set("discretisation", out.discretisationJson())
        .set("timing", timingJson(s, wall, s.stepCount()).set("discretisation_seconds", out.discretisationSeconds()));
    summary.write(opt.out / "summary.json");
    runInfo.set("end_time", io::utcNow());
    runInfo.write(opt.out / "run.json");
    std::string headline;
    for (const auto& o : observers)
        if (!o->headline().empty()) headline += "; " + o->headline();
    std::fprintf(stderr, "rbcsph: done in %.1f s; summary in %s%s\n", wall, (opt.out / "summary.json").c_str(),
                 headline.c_str());
    if (opt.plots)
        runPlotScript(opt.scriptsDir,
                      !scene.cells.empty() ? "plot_cell.py" : scene.walls ? "plot_vessel.py" : "plot_channel.py", opt.out);
    return kExitOk;
}

}  // namespace rbcsph::scenario
