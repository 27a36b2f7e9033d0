// Placeholder until the membrane module lands (issue 3); replaced by the real command.
#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "core/error.hpp"

namespace rbcsph::app {
void addRelaxCommand(CLI::App& app, Action& action) {
    auto* cmd = app.add_subcommand("relax", "Membrane rest shape (not built yet)");
    cmd->callback([&action] { action = [] { throw UserError("relax: not available in this build"); return 0; }; });
}
}  // namespace rbcsph::app
