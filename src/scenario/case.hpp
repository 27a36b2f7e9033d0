#pragma once
/// \file A case: a TOML file (or text) read and validated into a CaseSpec, nothing built and no
/// file touched yet. The one entry point for the program (`rbcsph run`), the tests, the
/// benchmarks and the Python module.
///
///   Case c = Case::fromFile("cases/shear.toml", {"time.end=1e-3"});   // every key checked
///   Scene scene = buildScene(c.spec());                               // particles, parameters, parts
///   auto sim = makeSimulation(scene, std::move(scene.particles));     // force terms wired
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/config.hpp"
#include "scenario/cells.hpp"
#include "scenario/channel.hpp"
#include "scenario/fluids.hpp"

namespace rbcsph::scenario {

/// Every key of a case, validated (SI units): the parts of its scene.
struct CaseSpec {
    std::string kind = "channel";  ///< case.kind: "channel" (fluid and walls) or "cell" (and cells)
    std::string description;       ///< case.description
    /// domain, fluid (plasma), sph, drive, walls, time, output, limits.
    ChannelCase channel;
    /// The cells and what they share (kind = "cell": one cell, from [membrane] and [cytoplasm]).
    std::optional<CellsSpec> cells;
    /// Regions of other fluids ([[region]]) and the viscous step (time.viscosity...).
    FluidsSpec fluids;
    /// Seconds between samples of the parts' metrics (cell.csv; a channel samples at frames).
    Real sampleInterval() const noexcept { return cells ? cells->cellInterval : channel.outputInterval; }
};

/// Read and validate every key (cfg.finish() rejects unknown ones before the cross-key checks).
/// Throws UserError naming the file, key and value.
CaseSpec parseCase(io::Config& cfg);

class Case {
public:
    /// A case file with `--set`-style overrides ("section.key=value").
    static Case fromFile(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
    /// TOML text; `sourceName` names it in messages.
    static Case fromString(std::string_view toml, std::string sourceName = "<string>",
                           const std::vector<std::string>& overrides = {});
    /// The case a run directory was started from (its config.resolved.toml, every default
    /// filled in), for `--resume`; only time.end may be overridden (the run continues as it was).
    static Case fromRunDirectory(const std::filesystem::path& dir, const std::vector<std::string>& overrides = {});

    const CaseSpec& spec() const noexcept { return spec_; }
    /// The configuration as read: `resolvedToml()`, and `fail()` for checks made later.
    const io::Config& config() const noexcept { return cfg_; }

private:
    explicit Case(io::Config cfg, const std::vector<std::string>& overrides);
    io::Config cfg_;
    CaseSpec spec_;
};

}  // namespace rbcsph::scenario
