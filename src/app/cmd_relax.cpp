/// \file `rbcsph relax [CASE.toml] --out DIR [--set section.key=value ...] [--overwrite]`:
/// the membrane rest shape (paper section 2.1). Parses arguments, loads and validates the case,
/// hands over to scenario::runRelaxCase.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "io/config.hpp"
#include "scenario/rbc_relax.hpp"

namespace rbcsph::app {

namespace {
struct RelaxArgs {
    std::string caseFile;
    std::string out;
    std::vector<std::string> sets;
    bool overwrite = false;
};

std::string commandLineOf(const RelaxArgs& a) {
    std::string s = "rbcsph relax";
    if (!a.caseFile.empty()) s += " " + a.caseFile;
    s += " --out " + a.out;
    for (const auto& v : a.sets) s += " --set " + v;
    if (a.overwrite) s += " --overwrite";
    return s;
}
}  // namespace

void addRelaxCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<RelaxArgs>();
    auto* cmd = app.add_subcommand(
        "relax",
        "Membrane rest shape (paper section 2.1): relax the 88-particle ring from a circle by "
        "energy minimisation or dissipative dynamics; writes shape.csv, energy.csv, summary.json, "
        "shape.vtp and figures. Keys: docs/membrane.md.");
    cmd->add_option("case", args->caseFile,
                    "Case file (TOML, e.g. cases/rbc_rest.toml); built-in defaults if omitted");
    cmd->add_option("--out", args->out, "Output directory")->required();
    cmd->add_option("--set", args->sets, "Override a key, e.g. --set membrane.preset=table-1")
        ->take_all();
    cmd->add_flag("--overwrite", args->overwrite, "Replace the contents of a non-empty --out");
    cmd->callback([args, &action] {
        action = [args] {
            io::Config cfg = args->caseFile.empty() ? io::Config::fromString("", "<defaults>")
                                                    : io::Config::fromFile(args->caseFile);
            for (const auto& s : args->sets) cfg.applyOverride(s);
            const scenario::RelaxCase c = scenario::readRelaxCase(cfg);
            scenario::RelaxRunOptions o;
            o.outDir = args->out;
            o.overwrite = args->overwrite;
            o.commandLine = commandLineOf(*args);
            o.scriptsDir = RBCSPH_SCRIPTS_DIR;
            return scenario::runRelaxCase(c, cfg, o);
        };
    });
}

}  // namespace rbcsph::app
