/// libFuzzer target for the case-file loader (issue 6 item 4): io::Config::fromString on
/// arbitrary bytes, then every kind of getter, an override, finish() and resolvedToml().
///
/// Allowed outcome: success or rbcsph::UserError. Anything else is a finding: a crash, a
/// sanitizer report (ASan, UBSan), any other exception (uncaught, so libFuzzer reports it), a
/// UserError whose message is empty or not one line, or a resolved configuration that does not
/// parse back to the same values. Built and run by fuzz/build_and_run.sh (clang, not in CMake).
///
/// Input format: TOML text; if the first byte is '!', the rest of the first line is applied as
/// a command-line override ("section.key=value") before the getters run.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "io/config.hpp"

namespace {

using rbcsph::UserError;
using rbcsph::io::Bounds;
using rbcsph::io::Config;

/// The loader's error contract: a non-empty message on one line.
void checkMessage(const UserError& e) {
    const std::string_view m = e.what();
    if (m.empty() || m.find('\n') != std::string_view::npos || m.find('\r') != std::string_view::npos) std::abort();
}

/// Run one getter; a UserError is an accepted answer (and must be one line). Returns false if
/// it threw.
template <class F>
bool attempt(F&& f) {
    try {
        f();
        return true;
    } catch (const UserError& e) {
        checkMessage(e);
        return false;
    }
}

/// Read the keys of a channel case the way scenario/channel.cpp does, each getter kind at least
/// once. Returns the number of getters that refused their value.
int readChannelKeys(Config& cfg) {
    int refused = 0;
    const auto attempt = [&refused](auto&& f) { refused += ::attempt(f) ? 0 : 1; };
    attempt([&] { cfg.string("case.kind", "channel", {"channel", "rbc_relax"}); });
    attempt([&] { cfg.string("case.description", ""); });
    attempt([&] { cfg.requiredReal("domain.length", Bounds::positive()); });
    attempt([&] { cfg.requiredReal("domain.width", Bounds::positive()); });
    attempt([&] { cfg.real("fluid.spacing", 2.5e-5, Bounds::positive()); });
    attempt([&] { cfg.real("fluid.density", 1025.0, Bounds::positive()); });
    attempt([&] { cfg.realOrAuto("fluid.sound_speed", std::nullopt, Bounds::positive()); });
    attempt([&] { cfg.string("fluid.eos", "linear", {"linear", "tait"}); });
    attempt([&] { cfg.real("fluid.background_pressure", 0.0, Bounds::nonNegative()); });
    attempt([&] { cfg.real("sph.h_over_dx", 1.3, Bounds::closed(1.0, 2.0)); });
    attempt([&] { cfg.real("drive.body_force", 0.0); });
    attempt([&] { cfg.realOrAuto("time.dt", 1e-9, Bounds{0.0, 1.0, true, true}); });
    attempt([&] { cfg.boolean("output.frames", true); });
    attempt([&] { cfg.integer("limits.max_particles", 20'000'000, 1, 2'000'000'000); });
    attempt([&] { cfg.integer("limits.max_memory_bytes", 8LL << 30, 1, std::int64_t{1} << 50); });
    attempt([&] { cfg.stringList("output.fields", {"velocity"}, {"velocity", "density", "pressure"}); });
    attempt([&] { cfg.stringList("output.tags", {}); });
    // [[wall]] tables (issue 12): an array of tables, a point, a file name.
    attempt([&] { cfg.tableCount("wall"); });
    attempt([&] { cfg.string("wall[0].shape", "plate", {"plate", "circle", "stenosis", "polygon"}); });
    attempt([&] { cfg.requiredVec2("wall[0].centre", Bounds::positive()); });
    attempt([&] { cfg.requiredPath("wall[1].file"); });
    (void)cfg.has("domain");
    (void)cfg.has("fluid.spacing");
    attempt([&] { cfg.fail("domain.length", "cross-key check"); });
    return refused - 1;  // fail() always throws
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view text(reinterpret_cast<const char*>(data), size);
    std::string_view assignment;
    if (!text.empty() && text.front() == '!') {
        const std::size_t nl = text.find('\n');
        assignment = text.substr(1, nl == std::string_view::npos ? std::string_view::npos : nl - 1);
        text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    }
    std::optional<Config> cfg;
    try {
        cfg.emplace(Config::fromString(text, "<fuzz>"));
        if (!assignment.empty()) cfg->applyOverride(assignment);
    } catch (const UserError& e) {
        checkMessage(e);
        if (!cfg) return 0;  // not TOML: nothing more to exercise
    }
    const int refused = readChannelKeys(*cfg);
    const bool finished = attempt([&] { cfg->finish(); });

    // The resolved configuration is written beside every run: it must always be valid TOML and,
    // for an accepted case, give back the same values (so a run can be repeated from it).
    const std::string resolved = cfg->resolvedToml();
    try {
        Config again = Config::fromString(resolved, "<fuzz>");
        const int refusedAgain = readChannelKeys(again);
        if (refused == 0 && finished && (refusedAgain != 0 || again.resolvedToml() != resolved)) std::abort();
    } catch (const UserError&) {
        std::abort();  // resolvedToml() produced text its own parser refuses
    }
    return 0;
}
