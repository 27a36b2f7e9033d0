#include "scenario/run_output.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"

namespace rbcsph::scenario {

namespace fs = std::filesystem;

RunOutput::RunOutput(const fs::path& dir, bool frames)
    : dir_(dir),
      frames_(frames),
      pvd_(dir / "run.pvd"),
      csv_(dir / "series.csv", {{"time", "s"},
                                {"step", "1"},
                                {"kinetic_energy", "J/m"},
                                {"max_speed", "m/s"},
                                {"density_error_max", "1"},
                                {"density_error_mean", "1"},
                                {"momentum_x", "kg/s"},
                                {"momentum_y", "kg/s"}}) {
    if (frames_) fs::create_directories(dir_ / "frames");
}

void RunOutput::frame(const sim::Simulation& s) {
    if (frames_) {
        char name[64];
        std::snprintf(name, sizeof name, "frames/frame_%06d.vtu", frameIndex_);
        io::writeVtu(dir_ / name, s.particles(), s.time());
        pvd_.add(s.time(), name);
    }
    ++frameIndex_;
    series(s);
}

void RunOutput::series(const sim::Simulation& s) {
    const auto& ps = s.particles();
    const auto& rho0 = s.params().fluid.phases.rho0;
    Real ke = 0, vmax = 0, emax = 0, esum = 0, px = 0, py = 0;
    std::size_t nf = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.phaseOf(i) == Phase::Wall) continue;
        const Real v2 = ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i];
        ke += 0.5 * ps.mass[i] * v2;
        vmax = std::max(vmax, std::sqrt(v2));
        const Real e = std::fabs(ps.rho[i] / rho0[static_cast<std::size_t>(ps.phase[i])] - 1.0);
        emax = std::max(emax, e);
        esum += e;
        px += ps.mass[i] * ps.vx[i];
        py += ps.mass[i] * ps.vy[i];
        ++nf;
    }
    csv_.row({s.time(), static_cast<Real>(s.stepCount()), ke, vmax, emax, nf ? esum / static_cast<Real>(nf) : 0.0, px, py});
    csv_.flush();
}

double runTimeLoop(sim::Simulation& s, const TimeLoop& loop, const RunOptions& opt) {
    const Real dt = s.dt();
    const auto steps = static_cast<long long>(std::ceil(loop.endTime / dt - 1e-6));
    const Real perFrame = loop.frameInterval / dt, perSample = loop.sampleInterval / dt;
    auto nextOf = [](Real per, long long no, long long k) {
        return std::max(k + 1, static_cast<long long>(std::llround(per * static_cast<Real>(no))));
    };
    long long frameNo = 1, sampleNo = 1;
    long long nextFrame = nextOf(perFrame, 1, 0), nextSample = nextOf(perSample, 1, 0);
    if (loop.onFrame) loop.onFrame();
    if (loop.onSample) loop.onSample();
    const auto t0 = std::chrono::steady_clock::now();
    auto lastReport = t0;
    try {
        for (long long k = 1; k <= steps; ++k) {
            s.step();
            if (k == nextSample || k == steps) {
                if (loop.onSample) loop.onSample();
                nextSample = nextOf(perSample, ++sampleNo, k);
            }
            if (k == nextFrame || k == steps) {
                if (loop.onFrame) loop.onFrame();
                nextFrame = nextOf(perFrame, ++frameNo, k);
            }
            const auto now = std::chrono::steady_clock::now();
            if (opt.progress && std::chrono::duration<double>(now - lastReport).count() > 0.5) {
                opt.progress(static_cast<double>(k) / static_cast<double>(steps), s.time());
                lastReport = now;
            }
        }
    } catch (const InstabilityError&) {
        // Keep the state that failed, for ParaView, beside the last good frame.
        io::writeVtu(opt.out / "failed_state.vtu", s.particles(), s.time());
        io::Json fail;
        fail.set("status", "unstable").set("time", s.time()).set("step", s.stepCount());
        fail.write(opt.out / "summary.json");
        throw;
    }
    if (opt.progress) opt.progress(1.0, s.time());
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

io::Json timingJson(const sim::Simulation& s, double wallSeconds, long long steps) {
    io::Json t;
    t.set("wall_seconds", wallSeconds);
    t.set("steps", steps);
    t.set("particles", static_cast<long long>(s.particles().size()));
    t.set("particle_steps_per_second",
          wallSeconds > 0 ? static_cast<Real>(s.particles().size()) * static_cast<Real>(steps) / wallSeconds : 0.0);
    io::Json phases;
    for (const auto& [name, sec] : s.timers().entries()) phases.set(name, sec);
    t.set("phase_seconds", phases);
    return t;
}

void runPlotScript(const std::string& scriptsDir, const std::string& script, const fs::path& dir) {
    const fs::path py = "/usr/bin/python3";
    const fs::path sc = fs::path(scriptsDir) / script;
    if (!fs::exists(py) || !fs::exists(sc)) {
        std::fprintf(stderr, "rbcsph: warning: no figures (%s or %s missing)\n", py.c_str(), sc.c_str());
        return;
    }
    const std::string cmd = "'" + py.string() + "' '" + sc.string() + "' '" + dir.string() + "'";
    if (std::system(cmd.c_str()) != 0)
        std::fprintf(stderr, "rbcsph: warning: figure script %s failed (is python3-matplotlib installed?)\n",
                     script.c_str());
}

}  // namespace rbcsph::scenario
