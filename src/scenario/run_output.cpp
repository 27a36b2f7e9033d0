#include "scenario/run_output.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"
#include "io/run_dir.hpp"

namespace rbcsph::scenario {

namespace fs = std::filesystem;

namespace {

/// series.csv: the run's totals, then the discretisation's quality (analysis/discretisation.hpp;
/// distances in units of the lattice spacing dx, density deviations per phase, 0 for a phase
/// the case does not have).
std::vector<io::CsvColumn> seriesColumns() {
    std::vector<io::CsvColumn> c{{"time", "s"},
                                 {"step", "1"},
                                 {"kinetic_energy", "J/m"},
                                 {"max_speed", "m/s"},
                                 {"density_error_max", "1"},
                                 {"density_error_mean", "1"},
                                 {"momentum_x", "kg/s"},
                                 {"momentum_y", "kg/s"},
                                 // issue 14: the frame's step's implicit viscous solve
                                 {"viscous_iterations", "1"},
                                 {"viscous_residual", "1"},
                                 {"nn_min", "dx"},
                                 {"nn_p1", "dx"},
                                 {"nn_median", "dx"},
                                 {"empty_disc", "dx"}};
    for (Phase p : analysis::kDensityPhases) {
        const std::string name(phaseName(p));
        c.push_back({name + "_density_dev_p99", "1"});
        c.push_back({name + "_density_dev_max", "1"});
        c.push_back({name + "_density_mean_dev", "1"});
    }
    return c;
}

/// The worst discretisation so far as a flat array (checkpoints) and back.
std::vector<Real> flatten(const analysis::DiscretisationQuality& q, Real firstTime) {
    std::vector<Real> v{static_cast<Real>(q.fluidCount), q.nnMin, q.nnP1, q.nnMedian, q.emptyDisc};
    for (const auto& d : q.density) v.insert(v.end(), {static_cast<Real>(d.count), d.p99, d.max, d.mean});
    v.push_back(firstTime);
    return v;
}
analysis::DiscretisationQuality unflatten(const std::vector<Real>& v, Real& firstTime) {
    analysis::DiscretisationQuality q;
    RBCSPH_CHECK_EQ(v.size(), 6 + 4 * q.density.size());
    q.fluidCount = static_cast<std::size_t>(v[0]);
    q.nnMin = v[1];
    q.nnP1 = v[2];
    q.nnMedian = v[3];
    q.emptyDisc = v[4];
    for (std::size_t k = 0; k < q.density.size(); ++k) {
        auto& d = q.density[k];
        d.count = static_cast<std::size_t>(v[5 + 4 * k]);
        d.p99 = v[6 + 4 * k];
        d.max = v[7 + 4 * k];
        d.mean = v[8 + 4 * k];
    }
    firstTime = v.back();
    return q;
}

// The one piece of process-wide state: signal handlers can only talk through a flag. It is
// read and cleared by the loop that installed the handlers.
volatile std::sig_atomic_t gStopRequested = 0;
extern "C" void requestStop(int) { gStopRequested = 1; }

/// Installs SIGINT/SIGTERM handlers for the lifetime of a loop and restores the old ones.
class StopSignals {
public:
    StopSignals() {
        gStopRequested = 0;
        oldInt_ = std::signal(SIGINT, requestStop);
        oldTerm_ = std::signal(SIGTERM, requestStop);
    }
    ~StopSignals() {
        std::signal(SIGINT, oldInt_);
        std::signal(SIGTERM, oldTerm_);
    }
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

private:
    void (*oldInt_)(int);
    void (*oldTerm_)(int);
};

std::string frameName(int index) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%06d.vtu", index);
    return name;
}

}  // namespace

const std::vector<Real>& checkpointArray(const io::Checkpoint& c, const std::string& key) {
    const auto it = c.extra.find(key);
    if (it == c.extra.end()) throw UserError("checkpoint: missing state '" + key + "' (written by another case kind?)");
    return it->second;
}

RunOptions runOptions(const std::string& caseFile, const std::string& out, bool resume,
                      const std::vector<std::string>& overrides, bool overwrite, int threads, bool plots,
                      const std::string& scriptsDir) {
    if (!resume && (caseFile.empty() || out.empty()))
        throw UserError("run: a case file and --out DIR are required (or --resume DIR)");
    if (threads > 0) omp_set_num_threads(threads);
    RunOptions o;
    o.caseFile = caseFile;
    o.out = out;
    o.resume = resume;
    o.overrides = overrides;
    o.overwrite = overwrite;
    o.threads = omp_get_max_threads();
    o.commandLine = resume ? "rbcsph run --resume " + out : "rbcsph run " + caseFile + " --out " + out;
    for (const auto& s : overrides) o.commandLine += " --set " + s;
    o.scriptsDir = scriptsDir;
    o.plots = plots;
    return o;
}

io::Checkpoint loadRunCheckpoint(const fs::path& dir) {
    const fs::path latest = dir / "checkpoint.bin";
    try {
        return io::readCheckpoint(latest);
    } catch (const UserError& e) {
        const fs::path prev = latest.string() + ".prev";
        if (!fs::exists(prev)) throw;
        std::fprintf(stderr, "rbcsph: warning: %s; resuming from the previous checkpoint %s\n", e.what(),
                     prev.c_str());
        return io::readCheckpoint(prev);
    }
}

std::optional<io::Checkpoint> startRunDirectory(const io::Config& cfg, const RunOptions& opt, io::Json& runInfo) {
    runInfo = io::buildInfoJson(opt.threads, opt.commandLine);
    if (opt.resume) {
        auto c = loadRunCheckpoint(opt.out);
        if (!opt.overrides.empty())  // an extended end: the resolved config says what was run
            io::writeFileAtomic(opt.out / "config.resolved.toml", cfg.resolvedToml());
        runInfo.set("resumed_from_time", c.time).set("resumed_from_step", c.step);
        runInfo.write(opt.out / "run.json");
        std::fprintf(stderr, "rbcsph: resuming %s at step %lld, t = %.6g s\n", opt.out.c_str(), c.step, c.time);
        return c;
    }
    io::prepareOutputDir(opt.out, opt.overwrite);
    io::writeFileAtomic(opt.out / "config.resolved.toml", cfg.resolvedToml());
    runInfo.write(opt.out / "run.json");
    return std::nullopt;
}

void saveSimulation(const sim::Simulation& s, io::Checkpoint& c) {
    c.time = s.time();
    c.step = s.stepCount();
    c.particles = s.particles();
    c.extra["sim.neighbour_x"] = s.neighbourBuildX();
    c.extra["sim.neighbour_y"] = s.neighbourBuildY();
    const sim::ViscousSolveTotals& vt = s.viscousTotals();
    c.extra["sim.viscous_totals"] = {static_cast<Real>(vt.solves), static_cast<Real>(vt.iterations),
                                     static_cast<Real>(vt.maxIterations), vt.maxResidual};
    c.extra["sim.shifting"] = {static_cast<Real>(s.shiftsCapped()), s.volumeDensityOffsetTotal()};
}

void restoreSimulation(sim::Simulation& s, const io::Checkpoint& c) {
    s.setClock(c.time, c.step);
    s.restoreNeighbours(checkpointArray(c, "sim.neighbour_x"), checkpointArray(c, "sim.neighbour_y"));
    const auto& v = checkpointArray(c, "sim.viscous_totals");
    s.setViscousTotals({static_cast<long long>(v.at(0)), static_cast<long long>(v.at(1)), static_cast<int>(v.at(2)),
                        v.at(3)});
    const auto& shifting = checkpointArray(c, "sim.shifting");
    s.setShiftingTotals(static_cast<long long>(shifting.at(0)), shifting.at(1));
}

io::CsvWriter openRunCsv(const fs::path& file, const std::vector<io::CsvColumn>& columns,
                         const io::Checkpoint* resume) {
    return resume ? io::CsvWriter(file, columns, resume->time) : io::CsvWriter(file, columns);
}

RunOutput::RunOutput(const fs::path& dir, bool frames, Real spacing, const io::Checkpoint* resume)
    : dir_(dir), frames_(frames), spacing_(spacing), pvd_(dir / "run.pvd") {
    RBCSPH_CHECK_GT(spacing_, 0.0);
    if (frames_) fs::create_directories(dir_ / "frames");
    csv_ = std::make_unique<io::CsvWriter>(openRunCsv(dir / "series.csv", seriesColumns(), resume));
    if (!resume) return;
    worst_ = unflatten(checkpointArray(*resume, "output.discretisation_worst"), worstFirstTime_);
    frameTimes_ = checkpointArray(*resume, "output.frame_times");
    frameIndex_ = static_cast<int>(frameTimes_.size());
    std::vector<std::pair<Real, std::string>> entries;
    if (frames_)
        for (int i = 0; i < frameIndex_; ++i) entries.emplace_back(frameTimes_[static_cast<std::size_t>(i)], frameName(i));
    pvd_.setEntries(entries);
}

void RunOutput::save(io::Checkpoint& c) const {
    c.extra["output.frame_times"] = frameTimes_;
    c.extra["output.discretisation_worst"] = flatten(worst_, worstFirstTime_);
}

io::Json RunOutput::discretisationJson() const {
    const auto& w = worst_;
    const auto& t = thresholds_;
    io::Json worst;
    worst.set("nn_min_dx", w.nnMin).set("nn_p1_dx", w.nnP1).set("nn_median_dx", w.nnMedian).set("empty_disc_dx", w.emptyDisc);
    for (std::size_t k = 0; k < w.density.size(); ++k) {
        if (w.density[k].count == 0) continue;
        const std::string name(phaseName(analysis::kDensityPhases[k]));
        worst.set(name + "_density_dev_p99", w.density[k].p99)
            .set(name + "_density_dev_max", w.density[k].max)
            .set(name + "_density_mean_dev", w.density[k].mean);
    }
    io::Json th;
    th.set("nn_p1_at_least_dx", t.nnP1Min)
        .set("nn_min_at_least_dx", t.nnMin)
        .set("empty_disc_at_most_dx", t.emptyDiscMax)
        .set("density_dev_p99_at_most", t.densityP99Max)
        .set("density_dev_max_at_most", t.densityMaxMax);
    std::string violations;
    for (const auto& v : analysis::thresholdViolations(w, t)) violations += (violations.empty() ? "" : "; ") + v;
    io::Json j;
    j.set("worst", worst)
        .set("thresholds", th)
        .set("within_thresholds", violations.empty())
        .set("violations", violations)
        .set("first_violation_time_s", worstFirstTime_);
    return j;
}

void RunOutput::frame(const sim::Simulation& s) {
    if (frames_) {
        const std::string name = frameName(frameIndex_);
        io::writeVtu(dir_ / name, s.particles(), s.time());
        pvd_.add(s.time(), name);
    }
    frameTimes_.push_back(s.time());
    ++frameIndex_;
    series(s);
}

void RunOutput::series(const sim::Simulation& s) {
    const auto& ps = s.particles();
    Real ke = 0, vmax = 0, emax = 0, esum = 0, px = 0, py = 0;
    std::size_t nf = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.phaseOf(i) == Phase::Wall) continue;
        const Real v2 = ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i];
        ke += 0.5 * ps.mass[i] * v2;
        vmax = std::max(vmax, std::sqrt(v2));
        const Real e = std::fabs(ps.rho[i] / ps.rho0[i] - 1.0);
        emax = std::max(emax, e);
        esum += e;
        px += ps.mass[i] * ps.vx[i];
        py += ps.mass[i] * ps.vy[i];
        ++nf;
    }
    const solver::CgStats& vs = s.lastViscousSolve();
    const auto t0 = std::chrono::steady_clock::now();
    const analysis::DiscretisationQuality q = analysis::measureDiscretisation(ps, s.cells(), spacing_);
    measureSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<Real> row{s.time(), static_cast<Real>(s.stepCount()), ke, vmax, emax,
                          nf ? esum / static_cast<Real>(nf) : 0.0, px, py, static_cast<Real>(vs.iterations), vs.residual,
                          q.nnMin, q.nnP1, q.nnMedian, q.emptyDisc};
    for (const auto& d : q.density) row.insert(row.end(), {d.p99, d.max, d.mean});
    csv_->row(row);
    csv_->flush();
    worst_ = analysis::worstOf(worst_, q);
    const auto violations = analysis::thresholdViolations(q, thresholds_);
    if (!violations.empty() && worstFirstTime_ < 0) {
        // Once per run: the first frame past a threshold (series.csv has every frame).
        worstFirstTime_ = s.time();
        std::string what;
        for (const auto& v : violations) what += (what.empty() ? "" : "; ") + v;
        std::fprintf(stderr, "rbcsph: warning: discretisation at t = %.4g s: %s (issue 17 thresholds; every frame in "
                             "series.csv, the worst in summary.json)\n",
                     s.time(), what.c_str());
    }
}

double runTimeLoop(sim::Simulation& s, const TimeLoop& loop, const RunOptions& opt, const io::Checkpoint* resume) {
    const Real dt = s.dt();
    const auto steps = static_cast<long long>(std::ceil(loop.endTime / dt - 1e-6));
    auto schedule = [dt](Real interval, long long no, long long k) {
        if (interval <= 0) return std::numeric_limits<long long>::max();
        return std::max(k + 1, static_cast<long long>(std::llround(interval / dt * static_cast<Real>(no))));
    };
    long long frameNo = 1, sampleNo = 1, ckptNo = 1, k0 = 0;
    if (resume) {
        const auto& counters = checkpointArray(*resume, "loop.counters");
        frameNo = static_cast<long long>(counters.at(0));
        sampleNo = static_cast<long long>(counters.at(1));
        ckptNo = static_cast<long long>(counters.at(2));
        k0 = resume->step;
    } else {
        if (loop.onFrame) loop.onFrame();
        if (loop.onSample) loop.onSample();
    }
    long long nextFrame = schedule(loop.frameInterval, frameNo, k0);
    long long nextSample = schedule(loop.sampleInterval, sampleNo, k0);
    long long nextCkpt = schedule(loop.checkpointInterval, ckptNo, k0);

    auto writeCheckpoint = [&] {
        io::Checkpoint c;
        c.time = s.time();
        c.step = s.stepCount();
        c.particles = s.particles();
        c.extra["loop.counters"] = {static_cast<Real>(frameNo), static_cast<Real>(sampleNo), static_cast<Real>(ckptNo)};
        if (loop.saveState) loop.saveState(c);
        saveSimulation(s, c);
        io::writeCheckpoint(opt.out / "checkpoint.bin", c);
    };

    std::optional<StopSignals> signals;
    if (opt.handleSignals) signals.emplace();
    const auto t0 = std::chrono::steady_clock::now();
    auto lastReport = t0;
    try {
        for (long long k = k0 + 1; k <= steps; ++k) {
            s.step();
            if (k == nextSample || k == steps) {
                if (loop.onSample) loop.onSample();
                nextSample = schedule(loop.sampleInterval, ++sampleNo, k);
            }
            if (k == nextFrame || k == steps) {
                if (loop.onFrame) loop.onFrame();
                nextFrame = schedule(loop.frameInterval, ++frameNo, k);
            }
            if (k == nextCkpt) {
                ++ckptNo;  // counted before writing: a resumed run schedules the next one
                writeCheckpoint();
                nextCkpt = schedule(loop.checkpointInterval, ckptNo, k);
            }
            if ((opt.handleSignals && gStopRequested) || (opt.stopRequested && opt.stopRequested())) {
                writeCheckpoint();
                throw Interrupted("interrupted at step " + std::to_string(k) + ", t = " + std::to_string(s.time()) +
                                  " s; checkpoint written, continue with: rbcsph run --resume " + opt.out.string());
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

std::string timeStepExcess(Real dt, Real limit, const std::string& which) {
    if (!(dt > limit * (1 + 1e-9))) return "";
    char msg[256];
    std::snprintf(msg, sizeof msg, "time.dt = %.4g s exceeds the %s stability limit %.4g s", dt, which.c_str(), limit);
    return msg;
}

InstabilityError timeStepGuardError(const std::string& excess) {
    return InstabilityError(std::string("guard 'time step above its stability limit' at step 0, t = 0 s: ") + excess +
                                "; use time.dt = \"auto\" or a smaller step",
                            "time step above its stability limit", 0);
}

void guardTimeStep(Real dt, Real limit, const std::string& which, bool check, RunOutput& out,
                   const sim::Simulation& s) {
    const std::string msg = timeStepExcess(dt, limit, which);
    if (msg.empty()) return;
    if (!check) {
        std::fprintf(stderr, "rbcsph: warning: %s (time.check_stability = false)\n", msg.c_str());
        return;
    }
    out.frame(s);  // the last good state, for ParaView
    throw timeStepGuardError(msg);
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
