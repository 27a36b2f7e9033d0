#include "scenario/run_output.hpp"

#include <algorithm>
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
