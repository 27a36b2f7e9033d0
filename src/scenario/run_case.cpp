/// \file runCase: load a case, dispatch on [case] kind, run it with outputs.

#include <cstdio>
#include <limits>

#include "analysis/analytic.hpp"
#include "analysis/profile.hpp"
#include "core/error.hpp"
#include "io/config.hpp"
#include "io/run_dir.hpp"
#include "scenario/cell_case.hpp"
#include "scenario/channel.hpp"
#include "scenario/run_output.hpp"

namespace rbcsph::scenario {

namespace fs = std::filesystem;

namespace {

void writeProfileRows(io::CsvWriter& csv, const analysis::Profile& p, const ChannelCase& c, Real t) {
    for (std::size_t b = 0; b < p.y.size(); ++b)
        csv.row({t, p.y[b], p.vx[b], channelAnalytic(c, p.y[b], t), static_cast<Real>(p.count[b])});
}

int runChannel(io::Config& cfg, const RunOptions& opt) {
    const ChannelCase c = parseChannelCase(cfg);
    cfg.finish();
    BuiltChannel b = buildChannel(c);
    checkStepCount(cfg, c, b.params.dt);

    // Everything is validated: only now touch the file system.
    io::Json runInfo;
    const auto resume = startRunDirectory(cfg, opt, runInfo);
    const io::Checkpoint* ck = resume ? &*resume : nullptr;

    const std::size_t nParticles = b.particles.size();
    std::fprintf(stderr,
                 "rbcsph: channel %d x %d fluid particles + %d wall layers per side (%zu particles), "
                 "h = %.4g m, c = %.4g m/s (%s)\n"
                 "rbcsph: dt = %.4g s, %s; limits: cfl %.3g s, viscous %.3g s, force %.3g s\n",
                 b.along, b.across, b.wallLayers, nParticles, b.params.fluid.h, b.soundSpeed,
                 b.soundSpeedAuto ? "auto, Morris 1997" : "given", b.params.dt, b.dtChoice.c_str(), b.limits.cfl,
                 b.limits.viscous, b.limits.force);

    sim::Simulation s(b.params, ck ? ck->particles : std::move(b.particles));
    if (ck) restoreSimulation(s, *ck);
    else s.initialise();
    RunOutput out(opt.out, c.writeFrames, c.spacing, ck);
    if (!ck) guardTimeStep(b.params.dt, b.limits.smallest(), b.limits.limiting(), c.checkStability, out, s);
    const std::vector<io::CsvColumn> profileColumns{
        {"time", "s"}, {"y", "m"}, {"vx", "m/s"}, {"vx_analytic", "m/s"}, {"count", "1"}};
    io::CsvWriter profiles = openRunCsv(opt.out / "profiles.csv", profileColumns, ck);
    const Real peak = analysis::channelPeakSpeed(c.bodyForce, c.bottomVelocity, c.topVelocity, b.nu, c.width);
    const int bins = b.across;
    std::vector<Real> times, l2, linf;
    if (ck) {
        times = checkpointArray(*ck, "channel.times");
        l2 = checkpointArray(*ck, "channel.l2");
        linf = checkpointArray(*ck, "channel.linf");
    }
    auto sample = [&] {
        const auto p = analysis::binVelocityX(s.particles(), Phase::Plasma, 0.0, c.width, bins);
        writeProfileRows(profiles, p, c, s.time());
        profiles.flush();
        const Real t = s.time();
        const auto e = analysis::profileError(p, [&](Real y) { return channelAnalytic(c, y, t); }, peak);
        times.push_back(t);
        l2.push_back(e.l2);
        linf.push_back(e.linf);
        return p;
    };

    TimeLoop loop;
    loop.endTime = c.endTime;
    loop.frameInterval = c.outputInterval;
    loop.sampleInterval = c.outputInterval;
    loop.checkpointInterval = c.checkpointInterval;
    loop.onFrame = [&] {
        out.frame(s);
        sample();
    };
    loop.saveState = [&](io::Checkpoint& ckpt) {
        out.save(ckpt);
        ckpt.extra["channel.times"] = times;
        ckpt.extra["channel.l2"] = l2;
        ckpt.extra["channel.linf"] = linf;
    };
    const double wall = runTimeLoop(s, loop, opt, ck);
    const Real dt = s.dt();
    const long long steps = s.stepCount();

    // Final profile alone (profile.csv) with the analytic value at the final time.
    const auto pf = analysis::binVelocityX(s.particles(), Phase::Plasma, 0.0, c.width, bins);
    {
        io::CsvWriter last(opt.out / "profile.csv",
                           {{"y", "m"}, {"vx", "m/s"}, {"vx_analytic", "m/s"}, {"vx_steady", "m/s"}, {"count", "1"}});
        constexpr Real inf = std::numeric_limits<Real>::infinity();
        for (std::size_t k = 0; k < pf.y.size(); ++k)
            last.row({pf.y[k], pf.vx[k], channelAnalytic(c, pf.y[k], s.time()), channelAnalytic(c, pf.y[k], inf),
                      static_cast<Real>(pf.count[k])});
    }
    const auto steady = analysis::profileError(
        pf, [&](Real y) { return channelAnalytic(c, y, std::numeric_limits<Real>::infinity()); }, peak);

    io::Json summary;
    summary.set("status", "ok")
        .set("case", "channel")
        .set("particles", static_cast<long long>(s.particles().size()))
        .set("fluid_particles_across", b.across)
        .set("wall_layers", b.wallLayers)
        .set("smoothing_length_m", b.params.fluid.h)
        .set("sound_speed_m_per_s", b.soundSpeed)
        .set("regularisation", c.regularisation)
        .set("shifts_capped", s.shiftsCapped())
        .set("volume_density_offset_total_kg_per_m3", s.volumeDensityOffsetTotal())
        .set("dt_s", dt)
        .set("dt_limit", b.limits.limiting())
        .set("dt_limits_s", io::Json().set("cfl", b.limits.cfl).set("viscous", b.limits.viscous).set("force", b.limits.force))
        .set("analytic_peak_speed_m_per_s", peak)
        .set("sph_peak_speed_m_per_s", *std::max_element(pf.vx.begin(), pf.vx.end()))
        .set("profile_times_s", times)
        .set("profile_error_l2", l2)
        .set("profile_error_linf", linf)
        .set("final_error_l2", l2.back())
        .set("final_error_linf", linf.back())
        .set("steady_error_l2", steady.l2)
        .set("steady_error_linf", steady.linf)
        .set("discretisation", out.discretisationJson())
        .set("timing", timingJson(s, wall, steps).set("discretisation_seconds", out.discretisationSeconds()));
    summary.write(opt.out / "summary.json");
    runInfo.set("end_time", io::utcNow());
    runInfo.write(opt.out / "run.json");
    std::fprintf(stderr, "rbcsph: done in %.1f s; final profile error L2 %.3g, Linf %.3g (of peak %.3g m/s)\n", wall,
                 l2.back(), linf.back(), peak);
    if (opt.plots) runPlotScript(opt.scriptsDir, "plot_channel.py", opt.out);
    return kExitOk;
}

}  // namespace

int runCase(const RunOptions& opt) {
    io::Config cfg = [&] {
        if (opt.resume) {
            // The resolved configuration of the run, every default filled in: the same case.
            // Only the end may change: a run can be extended ("run longer to see whole turns");
            // anything else would make the continuation a different run.
            for (const auto& o : opt.overrides)
                if (o.rfind("time.end=", 0) != 0)
                    throw UserError("--resume: only --set time.end=... is allowed (the run continues as it was): " + o);
            return io::Config::fromFile(opt.out / "config.resolved.toml");
        }
        if (opt.caseFile.empty()) throw UserError("run: a case file is required (e.g. cases/poiseuille_startup.toml)");
        return io::Config::fromFile(opt.caseFile);
    }();
    for (const auto& o : opt.overrides) cfg.applyOverride(o);
    const std::string kind = cfg.string("case.kind", "channel", {"channel", "cell"});
    cfg.string("case.description", "");
    if (kind == "cell") return runCellCase(cfg, opt);
    return runChannel(cfg, opt);
}

}  // namespace rbcsph::scenario
