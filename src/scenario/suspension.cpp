#include "scenario/suspension.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/force_term.hpp"
#include "membrane/ring_energy.hpp"

namespace rbcsph::scenario {

namespace fs = std::filesystem;

namespace {
const std::vector<io::CsvColumn> kColumns{{"time", "s"},
                                          {"flux", "m^2/s"},
                                          {"mean_velocity", "m/s"},
                                          {"relative_apparent_viscosity", "1"},
                                          {"tube_hematocrit", "1"},
                                          {"discharge_hematocrit", "1"},
                                          {"tube_to_discharge", "1"},
                                          {"cell_free_layer_bottom", "m"},
                                          {"cell_free_layer_top", "m"}};
const std::vector<io::CsvColumn> kProfileColumns{{"time", "s"}, {"y", "m"}, {"vx", "m/s"}, {"cell_fraction", "1"}};
enum Col : std::size_t { kTime, kFlux, kMean, kMuRel, kHt, kHd, kRatio, kCflBottom, kCflTop };
/// Width of the columns along x over which the cell-free layer is averaged (m).
constexpr Real kLayerBin = 1e-6;
}  // namespace

SuspensionObserver::SuspensionObserver(const ChannelCase& ch, const FlatChannel& channel,
                                       const std::vector<CellPart>& cells, const fs::path& dir,
                                       const io::Checkpoint* resume)
    : ch_(ch), channel_(channel), cells_(cells), csv_(openRunCsv(dir / "suspension.csv", kColumns, resume)),
      profile_(openRunCsv(dir / "suspension_profile.csv", kProfileColumns, resume)) {
    if (!resume) return;
    const auto& flat = checkpointArray(*resume, "suspension.rows");
    const std::size_t w = kColumns.size();
    for (std::size_t k = 0; k + w <= flat.size(); k += w) rows_.emplace_back(flat.begin() + k, flat.begin() + k + w);
}

void SuspensionObserver::sample(const sim::Simulation& s) {
    const auto& ps = s.particles();
    const Box& box = s.params().box;
    const Real L = ch_.length, W = channel_.width;
    // Flux per unit depth: the x-velocity integrated over the section, averaged along the
    // period, (1/L) sum_i V_i vx_i over every fluid, cytoplasm and membrane particle
    // (V_i = m_i / rho_i).
    Real q = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.phaseOf(i) != Phase::Wall) q += ps.mass[i] / ps.rho[i] * ps.vx[i];
    q /= L;
    // Cells: enclosed areas (tube hematocrit) and their flux (discharge hematocrit
    // sum A_k u_k / (L Q), u_k the mean membrane speed), the nearest membrane point to each
    // wall in columns of kLayerBin along x.
    const auto bins = static_cast<std::size_t>(std::max<long>(1, std::lround(L / kLayerBin)));
    std::vector<Real> bottom(bins, std::numeric_limits<Real>::infinity()), top(bins, std::numeric_limits<Real>::infinity());
    Real area = 0, cellFlux = 0;
    for (const CellPart& c : cells_) {
        gatherRing(ps, box, s.indexOfId(), c.firstId, c.membraneCount, ring_);
        const Real a = membrane::signedArea(ring_);
        Real u = 0;
        for (std::size_t k = 0; k < c.membraneCount; ++k) u += ps.vx[s.indexOfId()[static_cast<std::size_t>(c.firstId) + k]];
        u /= static_cast<Real>(c.membraneCount);
        area += a;
        cellFlux += a * u;
        for (const Vec2& p : ring_) {
            const Real x = box.wrapX(p.x) - box.xlo;
            const auto b = std::min(bins - 1, static_cast<std::size_t>(x / L * static_cast<Real>(bins)));
            bottom[b] = std::min(bottom[b], p.y - channel_.y0);
            top[b] = std::min(top[b], channel_.y0 + W - p.y);
        }
    }
    auto meanFinite = [](const std::vector<Real>& v) {
        Real sum = 0;
        std::size_t n = 0;
        for (Real x : v)
            if (std::isfinite(x)) { sum += x; ++n; }
        return n ? sum / static_cast<Real>(n) : std::numeric_limits<Real>::quiet_NaN();
    };
    const Real ht = area / (L * W);
    const Real hd = q != 0 ? cellFlux / (L * q) : std::numeric_limits<Real>::quiet_NaN();
    // mu_app = rho F W^3 / (12 Q) (plane Poiseuille flow of a fluid of that viscosity under the
    // plasma's body force), relative to the plasma's viscosity.
    const Real muRel = q != 0 ? ch_.density * ch_.bodyForce * W * W * W / (12 * q) / ch_.viscosity
                              : std::numeric_limits<Real>::quiet_NaN();
    std::vector<Real> row{s.time(), q, q / W, muRel, ht, hd, ht / hd, meanFinite(bottom), meanFinite(top)};
    csv_.row(row);
    csv_.flush();
    rows_.push_back(std::move(row));
}

void SuspensionObserver::frame(const sim::Simulation& s) {
    const auto& ps = s.particles();
    const Real W = channel_.width;
    const auto bins = static_cast<std::size_t>(std::max<long>(1, std::lround(W / ch_.spacing)));
    std::vector<Real> sum(bins, 0.0), count(bins, 0.0), cells(bins, 0.0);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.phaseOf(i) == Phase::Wall) continue;
        const Real u = (ps.y[i] - channel_.y0) / W;
        if (u < 0 || u >= 1) continue;
        const auto b = std::min(bins - 1, static_cast<std::size_t>(u * static_cast<Real>(bins)));
        sum[b] += ps.vx[i];
        count[b] += 1;
        cells[b] += ps.cell[i] >= 0;
    }
    for (std::size_t b = 0; b < bins; ++b) {
        const Real y = channel_.y0 + (static_cast<Real>(b) + 0.5) * W / static_cast<Real>(bins);
        const Real n = count[b];
        profile_.row({s.time(), y, n > 0 ? sum[b] / n : 0.0, n > 0 ? cells[b] / n : 0.0});
    }
    profile_.flush();
}

void SuspensionObserver::save(io::Checkpoint& c) const {
    std::vector<Real> flat;
    for (const auto& r : rows_) flat.insert(flat.end(), r.begin(), r.end());
    c.extra["suspension.rows"] = std::move(flat);
}

void SuspensionObserver::summarise(const sim::Simulation&, io::Json& j) const {
    // Means over the second half of the samples (the developed part; from a uniform start the
    // cell-free layer takes 25-50 cell diameters of travel to form, Chien et al. 2020).
    const std::size_t from = rows_.size() / 2;
    auto mean = [&](Col k) {
        Real sum = 0;
        std::size_t n = 0;
        for (std::size_t r = from; r < rows_.size(); ++r)
            if (std::isfinite(rows_[r][k])) { sum += rows_[r][k]; ++n; }
        return n ? sum / static_cast<Real>(n) : std::numeric_limits<Real>::quiet_NaN();
    };
    const Real W = channel_.width;
    const Real nu = ch_.viscosity / ch_.density;
    io::Json o;
    o.set("flux_m2_per_s", mean(kFlux))
        .set("flux_no_cells_m2_per_s", ch_.bodyForce * W * W * W / (12 * nu))
        .set("relative_apparent_viscosity", mean(kMuRel))
        .set("tube_hematocrit", mean(kHt))
        .set("discharge_hematocrit", mean(kHd))
        .set("tube_to_discharge", mean(kRatio))
        .set("cell_free_layer_bottom_m", mean(kCflBottom))
        .set("cell_free_layer_top_m", mean(kCflTop))
        .set("initial_cell_free_layer_bottom_m", rows_.empty() ? 0.0 : rows_.front()[kCflBottom])
        .set("initial_cell_free_layer_top_m", rows_.empty() ? 0.0 : rows_.front()[kCflTop])
        .set("samples_averaged", static_cast<long long>(rows_.size() - from));
    j.set("suspension", std::move(o));
}

}  // namespace rbcsph::scenario
