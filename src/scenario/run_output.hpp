#pragma once
/// \file Output shared by every case: VTU frames + run.pvd, series.csv, run.json, the resolved
/// config, and the end-of-run timing block of summary.json.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/csv_writer.hpp"
#include "io/json_writer.hpp"
#include "io/vtk_writer.hpp"
#include "sim/simulation.hpp"

namespace rbcsph::scenario {

/// How the app asked for a run.
struct RunOptions {
    std::filesystem::path caseFile;     ///< empty: built-in defaults (where a case has them)
    std::filesystem::path out;
    std::vector<std::string> overrides; ///< "section.key=value"
    bool overwrite = false;
    int threads = 1;
    std::string commandLine;
    std::string scriptsDir;             ///< where the plot scripts live
    bool plots = true;
    /// Called now and then with (fraction done, simulated time).
    std::function<void(double, double)> progress;
};

/// Frames (frames/frame_NNNNNN.vtu listed in run.pvd) and series.csv.
class RunOutput {
public:
    RunOutput(const std::filesystem::path& dir, bool frames);
    /// Write a frame of the current state (if frames are on) and a series row.
    void frame(const sim::Simulation& s);
    /// Series row: time, kinetic energy, max speed, density error, momentum.
    void series(const sim::Simulation& s);
    int frameCount() const { return frameIndex_; }

private:
    std::filesystem::path dir_;
    bool frames_;
    io::PvdWriter pvd_;
    io::CsvWriter csv_;
    int frameIndex_ = 0;
};

/// The step loop of a run: frames every `frameInterval`, samples every `sampleInterval` (both
/// also at t = 0 and at the end), progress, and on an instability the failing state written to
/// failed_state.vtu and summary.json marked "unstable" before the error goes on (exit code 3).
struct TimeLoop {
    Real endTime = 0;
    Real frameInterval = 0;
    Real sampleInterval = 0;
    std::function<void()> onFrame;
    std::function<void()> onSample;
};
/// Returns the wall-clock seconds spent stepping.
double runTimeLoop(sim::Simulation& s, const TimeLoop& loop, const RunOptions& opt);

/// Timing and throughput for summary.json: wall seconds, steps, particle-steps/s, per phase.
io::Json timingJson(const sim::Simulation& s, double wallSeconds, long long steps);

/// Run `/usr/bin/python3 SCRIPT DIR`; warn (not fail) if python/matplotlib are missing.
void runPlotScript(const std::string& scriptsDir, const std::string& script, const std::filesystem::path& dir);

/// Run the case named by its [case] kind. Returns the exit code.
int runCase(const RunOptions& opt);

}  // namespace rbcsph::scenario
