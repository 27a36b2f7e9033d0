/// \file `rbcsph run`: one case, one output directory.
#include <CLI/CLI.hpp>
#include <memory>

#include "app/commands.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "scenario/run_output.hpp"

namespace rbcsph::app {

namespace {
struct RunArgs {
    std::string caseFile;
    std::string out;
    std::string resume;
    std::vector<std::string> sets;
    bool overwrite = false;
    bool noPlots = false;
    int threads = 0;
};
}  // namespace

void addRunCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<RunArgs>();
    auto* cmd = app.add_subcommand("run", "Run a case (TOML, SI units) and write its run directory");
    cmd->footer(
        "The run directory gets: config.resolved.toml (every default filled in), run.json (version,\n"
        "build, threads, times), frames/*.vtu + run.pvd (open in ParaView), series.csv, profile(s).csv,\n"
        "summary.json (headline metrics) and PNG figures. Nothing is written if the case is invalid.");
    auto* caseOpt = cmd->add_option("case", args->caseFile, "Case file, e.g. cases/poiseuille_startup.toml");
    auto* outOpt = cmd->add_option("--out,-o", args->out, "Output directory (must be new or empty unless --overwrite)");
    auto* resumeOpt = cmd->add_option("--resume", args->resume,
                                      "Continue the run in this directory from its last checkpoint "
                                      "(written every output.checkpoint_interval and on Ctrl-C)");
    resumeOpt->excludes(caseOpt)->excludes(outOpt);
    cmd->add_option("--set", args->sets, "Override a key: --set section.key=value (repeatable)");
    cmd->add_flag("--overwrite", args->overwrite, "Replace the contents of an existing output directory");
    cmd->add_option("--threads,-j", args->threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
    cmd->add_flag("--no-plots", args->noPlots, "Skip the PNG figures");
    cmd->callback([args, &action] {
        action = [args] {
            const bool resume = !args->resume.empty();
            scenario::RunOptions o =
                scenario::runOptions(args->caseFile, resume ? args->resume : args->out, resume, args->sets,
                                     args->overwrite, args->threads, !args->noPlots, RBCSPH_SCRIPTS_DIR);
            auto progress = std::make_shared<Progress>();
            o.progress = [progress](double f, double t) { progress->update(f, t); };
            return scenario::runCase(o);
        };
    });
}

}  // namespace rbcsph::app
