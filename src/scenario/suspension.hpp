#pragma once
/// \file The suspension's rheology in a periodic flat channel driven by a body force (issue
/// 13): suspension.csv, a time series of the flux, the apparent viscosity relative to the
/// plasma, the tube and discharge hematocrits and their ratio, and the cell-free layer at
/// each wall; their means over the second half of the run in summary.json; and at every frame
/// the velocity and the cells' share across the channel (suspension_profile.csv). docs/cells.md has
/// the definitions.
#include <filesystem>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/csv_writer.hpp"
#include "scenario/cells.hpp"
#include "scenario/channel.hpp"
#include "scenario/run_output.hpp"
#include "scenario/walls.hpp"

namespace rbcsph::scenario {

class SuspensionObserver final : public RunObserver {
public:
    /// `channel`: the walls' flat channel (y0, width); `cells` the scene's.
    SuspensionObserver(const ChannelCase& ch, const FlatChannel& channel, const std::vector<CellPart>& cells,
                       const std::filesystem::path& dir, const io::Checkpoint* resume);
    void sample(const sim::Simulation& s) override;
    /// suspension_profile.csv: across the channel in bins of dx, the mean x-velocity of every
    /// non-wall particle and the fraction of them that belong to a cell.
    void frame(const sim::Simulation& s) override;
    void save(io::Checkpoint& c) const override;
    void summarise(const sim::Simulation& s, io::Json& j) const override;

private:
    const ChannelCase& ch_;
    FlatChannel channel_;
    const std::vector<CellPart>& cells_;
    io::CsvWriter csv_, profile_;
    std::vector<std::vector<Real>> rows_;
    std::vector<Vec2> ring_;
};

}  // namespace rbcsph::scenario
