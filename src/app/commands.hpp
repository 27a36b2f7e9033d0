#pragma once
/// \file Subcommands of the rbcsph program. Each file cmd_NAME.cpp registers one subcommand;
/// its action runs after parsing and returns an exit code. The app holds no physics: it parses
/// arguments, loads the case (io), builds the scenario and reports.
#include <functional>

namespace CLI { class App; }

namespace rbcsph::app {

using Action = std::function<int()>;

/// `rbcsph run CASE.toml --out DIR [--set k=v ...] [--overwrite] [--threads N]`
void addRunCommand(CLI::App& app, Action& action);
/// `rbcsph relax [CASE.toml] --out DIR [...]`: the membrane rest shape (paper section 2.1).
void addRelaxCommand(CLI::App& app, Action& action);
/// `rbcsph bench [--problems ...] [--threads 1,2] [--json FILE]`: whole-step benchmarks.
void addBenchCommand(CLI::App& app, Action& action);

}  // namespace rbcsph::app
