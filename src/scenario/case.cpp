#include "scenario/case.hpp"

#include "core/error.hpp"

namespace rbcsph::scenario {

CaseSpec parseCase(io::Config& cfg) {
    CaseSpec c;
    c.kind = cfg.string("case.kind", "channel", {"channel", "cell"});
    c.description = cfg.string("case.description", "");
    if (c.kind == "cell") {
        CellsSpec cells;
        // A cell case shifts its fluid by default (issue 17; "none" is the paper's plain scheme).
        c.channel = parseChannelCase(
            cfg,
            [&](const ChannelCase& ch) {
                readFluidKeys(cfg, ch, c.fluids);
                readCellKeys(cfg, ch, cells);
            },
            "shifting");
        checkFluidKeys(cfg, c.channel, c.fluids);
        checkCellKeys(cfg, c.channel, cells);
        c.cells = std::move(cells);
    } else {
        c.channel = parseChannelCase(cfg, [&](const ChannelCase& ch) { readFluidKeys(cfg, ch, c.fluids); });
        checkFluidKeys(cfg, c.channel, c.fluids);
    }
    return c;
}

Case::Case(io::Config cfg, const std::vector<std::string>& overrides) : cfg_(std::move(cfg)) {
    for (const auto& o : overrides) cfg_.applyOverride(o);
    spec_ = parseCase(cfg_);
}

Case Case::fromFile(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
    return Case(io::Config::fromFile(file), overrides);
}

Case Case::fromString(std::string_view toml, std::string sourceName, const std::vector<std::string>& overrides) {
    return Case(io::Config::fromString(toml, std::move(sourceName)), overrides);
}

Case Case::fromRunDirectory(const std::filesystem::path& dir, const std::vector<std::string>& overrides) {
    // Only the end may change: a run can be extended ("run longer to see whole turns");
    // anything else would make the continuation a different run.
    for (const auto& o : overrides)
        if (o.rfind("time.end=", 0) != 0)
            throw UserError("--resume: only --set time.end=... is allowed (the run continues as it was): " + o);
    return Case(io::Config::fromFile(dir / "config.resolved.toml"), overrides);
}

}  // namespace rbcsph::scenario
