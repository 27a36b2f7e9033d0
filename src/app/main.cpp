/// \file Entry point: CLI parsing and the mapping of error channels to exit codes.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "app/commands.hpp"
#include "core/build_info.hpp"
#include "core/error.hpp"
#include "simd/target.hpp"

namespace {
/// The error contract is one line on stderr: a message that still holds a line break (from a
/// file name, say) is flattened here, the last place before it is printed.
std::string oneLine(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}
}  // namespace

int main(int argc, char** argv) {
    using namespace rbcsph;
    CLI::App app{
        "rbcsph: red blood cells deforming in microvessels, 2D SPH + spring-network membrane.\n"
        "Cases are TOML files in SI units (see cases/ and docs/). Examples:\n"
        "  rbcsph run cases/poiseuille_startup.toml --out runs/pois\n"
        "  rbcsph run cases/couette_startup.toml --out runs/c --set time.end=0.1 --overwrite\n"
        "  rbcsph relax cases/rbc_rest.toml --out runs/rest\n"
        "Exit codes: 0 ok, 1 internal error, 2 bad input, 3 unstable run.",
        "rbcsph"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("rbcsph ") + build::kVersion + " (" + build::kGitCommit + ")");
    app::Action action;
    app::addRunCommand(app, action);
    app::addRelaxCommand(app, action);
    app::addBenchCommand(app, action);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version print and succeed; a usage error is bad input: one line, exit 2.
        if (e.get_exit_code() == 0) return app.exit(e);
        std::fprintf(stderr, "rbcsph: error: %s (run with --help for usage)\n", oneLine(e.what()).c_str());
        return kExitUserError;
    }
    try {
        // A bad RBCSPH_SIMD is bad input, refused before any command writes anything.
        simd::chosenTarget();
        return action ? action() : kExitUserError;
    } catch (const UserError& e) {
        std::fprintf(stderr, "rbcsph: error: %s\n", oneLine(e.what()).c_str());
        return kExitUserError;
    } catch (const Interrupted& e) {
        std::fprintf(stderr, "rbcsph: %s\n", e.what());
        return kExitInterrupted;
    } catch (const InstabilityError& e) {
        std::fprintf(stderr, "rbcsph: unstable run: %s\n", oneLine(e.what()).c_str());
        return kExitInstability;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "rbcsph: internal error: %s\n", oneLine(e.what()).c_str());
        return kExitInternal;
    }
}
