#pragma once
/// \file What every case shares: the run directory's frames (VTU + run.pvd) and series.csv,
/// the step loop with frames, samples, progress, checkpoints and guards, resuming a run from
/// its checkpoint, timing for summary.json, and the figure scripts.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/discretisation.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/csv_writer.hpp"
#include "io/json_writer.hpp"
#include "io/vtk_writer.hpp"
#include "sim/simulation.hpp"

namespace rbcsph::scenario {

/// How the app asked for a run.
struct RunOptions {
    std::filesystem::path caseFile;     ///< the case (not used with resume)
    std::filesystem::path out;
    std::vector<std::string> overrides; ///< "section.key=value"
    bool overwrite = false;
    bool resume = false;                ///< continue the run in `out` from its checkpoint
    int threads = 1;
    std::string commandLine;
    std::string scriptsDir;             ///< where the plot scripts live
    bool plots = true;
    /// Called now and then with (fraction done, simulated time).
    std::function<void(double, double)> progress;
};

/// The checkpoint a resumed run starts from: DIR/checkpoint.bin, or DIR/checkpoint.bin.prev
/// when the newest is unreadable (with a warning naming what was wrong). UserError if neither.
io::Checkpoint loadRunCheckpoint(const std::filesystem::path& dir);

/// Start a run's directory: a new run validates nothing more but creates `opt.out` (refusing a
/// non-empty one unless overwrite) and writes config.resolved.toml and run.json; a resumed run
/// loads its checkpoint (returned). Call only after the whole case is validated.
std::optional<io::Checkpoint> startRunDirectory(const io::Config& cfg, const RunOptions& opt, io::Json& runInfo);

/// Put a resumed simulation in the checkpoint's state: clock and neighbour ranges (the
/// particles were given to its constructor).
void restoreSimulation(sim::Simulation& s, const io::Checkpoint& c);

/// A run's CSV file: new (header written) or, resuming from `resume`, cut back to its time and
/// appended to.
io::CsvWriter openRunCsv(const std::filesystem::path& file, const std::vector<io::CsvColumn>& columns,
                         const io::Checkpoint* resume);

/// Frames (frames/frame_NNNNNN.vtu listed in run.pvd) and series.csv, with the quality of
/// the discretisation at every frame (analysis/discretisation.hpp, issue 17).
class RunOutput {
public:
    /// New run, or (resume) continue after the frames and series rows up to `resume->time`.
    /// spacing: the lattice spacing dx (m), the unit of the discretisation columns.
    RunOutput(const std::filesystem::path& dir, bool frames, Real spacing, const io::Checkpoint* resume = nullptr);
    /// Write a frame of the current state (if frames are on) and a series row.
    void frame(const sim::Simulation& s);
    /// Series row: time, kinetic energy, max speed, density error, momentum, and the
    /// discretisation's quality; the first time a threshold is passed, one warning line on
    /// stderr.
    void series(const sim::Simulation& s);
    int frameCount() const { return frameIndex_; }
    /// Counters and the worst discretisation so far, to keep in a checkpoint.
    void save(io::Checkpoint& c) const;
    /// summary.json's "discretisation": the worst of every frame, the thresholds, whether they
    /// were kept, when one was first passed.
    io::Json discretisationJson() const;
    /// Wall-clock seconds spent measuring the discretisation (summary.json's timing).
    double discretisationSeconds() const noexcept { return measureSeconds_; }

private:
    std::filesystem::path dir_;
    bool frames_;
    Real spacing_;
    io::PvdWriter pvd_;
    std::unique_ptr<io::CsvWriter> csv_;
    int frameIndex_ = 0;
    std::vector<Real> frameTimes_;
    analysis::DiscretisationThresholds thresholds_{};
    analysis::DiscretisationQuality worst_{};
    Real worstFirstTime_ = -1;  ///< time of the first frame past a threshold (-1: none yet)
    double measureSeconds_ = 0;
};

/// A part's outputs and metrics during a run (a part's metrics and outputs live with the part:
/// the channel's profiles, a cell's cell.csv). The one driver (runCase) calls every observer at
/// each sample and frame; an observer restores its own state from the checkpoint it is built
/// with, saves it into each checkpoint, and adds its headline metrics to summary.json.
class RunObserver {
public:
    virtual ~RunObserver() = default;
    /// Every sampling interval, at t = 0 and at the end (before the frame of that step, if
    /// any). May throw InstabilityError (a part's own guard).
    virtual void sample(const sim::Simulation&) {}
    /// Every frame, at t = 0 and at the end (after the frame and its series row).
    virtual void frame(const sim::Simulation&) {}
    /// Once, after the last step (final files).
    virtual void finish(const sim::Simulation&) {}
    /// Its state, into a checkpoint being written.
    virtual void save(io::Checkpoint&) const {}
    /// Its headline metrics, into summary.json.
    virtual void summarise(const sim::Simulation&, io::Json&) const {}
    /// One line for the end of the log ("" for none).
    virtual std::string headline() const { return ""; }
};

/// The step loop of a run: frames every `frameInterval`, samples every `sampleInterval` (both
/// also at t = 0 and at the end), checkpoints every `checkpointInterval` (0: none) and when
/// SIGINT/SIGTERM arrives (then Interrupted is thrown, exit code 130), progress, and on an
/// instability the failing state written to failed_state.vtu and summary.json marked
/// "unstable" before the error goes on (exit code 3).
struct TimeLoop {
    Real endTime = 0;
    Real frameInterval = 0;
    Real sampleInterval = 0;
    Real checkpointInterval = 0;
    std::function<void()> onFrame;
    std::function<void()> onSample;
    /// Add the case's own state (histories, trackers) to a checkpoint being written.
    std::function<void(io::Checkpoint&)> saveState;
};
/// Returns the wall-clock seconds spent stepping. With `resume`, the loop continues after the
/// checkpoint's step (the simulation must already hold its state).
double runTimeLoop(sim::Simulation& s, const TimeLoop& loop, const RunOptions& opt,
                   const io::Checkpoint* resume = nullptr);

/// The guard on a given time step (issue 6): if dt exceeds `limit` (named `which`), write the
/// initial frame and throw InstabilityError (exit 3); with `check` false only warn.
void guardTimeStep(Real dt, Real limit, const std::string& which, bool check, RunOutput& out,
                   const sim::Simulation& s);

/// Timing and throughput for summary.json: wall seconds, steps, particle-steps/s, per phase.
io::Json timingJson(const sim::Simulation& s, double wallSeconds, long long steps);

/// Run `/usr/bin/python3 SCRIPT DIR`; warn (not fail) if python/matplotlib are missing.
void runPlotScript(const std::string& scriptsDir, const std::string& script, const std::filesystem::path& dir);

/// Run the case named by its [case] kind (or resume the run in opt.out). Returns the exit code.
int runCase(const RunOptions& opt);

/// A named array from a checkpoint's extra state; UserError if missing.
const std::vector<Real>& checkpointArray(const io::Checkpoint& c, const std::string& key);

}  // namespace rbcsph::scenario
