#include "coupling/membrane_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace rbcsph::coupling {

MembraneContact::MembraneContact(std::vector<Ring> rings, sph::RepulsionMonaghan1994 law)
    : rings_(std::move(rings)), law_(law) {
    RBCSPH_CHECK_GT(law_.r0, Real{0});
    for (std::size_t k = 0; k < rings_.size(); ++k)
        for (std::size_t j = 0; j < rings_[k].n; ++j) {
            cellOf_.push_back(static_cast<std::int32_t>(k));
            idOf_.push_back(rings_[k].firstId + static_cast<std::int64_t>(j));
        }
}

Real MembraneContact::stableTimeStep(const ParticleSet&) const { return std::numeric_limits<Real>::infinity(); }

void MembraneContact::accelerations(const ForceContext& ctx, std::vector<AddedAcceleration>& out) {
    const auto& ps = ctx.particles;
    const Box& box = ctx.box;
    const std::size_t m = idOf_.size();
    pos_.resize(m);
    acc_.assign(m, Vec2{});
    mass_.resize(m);
    for (std::size_t a = 0; a < m; ++a) {
        const std::uint32_t i = ctx.indexOfId[static_cast<std::size_t>(idOf_[a])];
        pos_[a] = ps.pos(i);
        mass_[a] = ps.mass[i];
    }
    // Bins at least r0 wide (x periodic or closed, y clamped): a pair within r0 lies in the
    // same or neighbouring bins. Counting sort keeps id order inside each bin.
    const Real r0 = law_.r0;
    const auto nx = static_cast<std::int64_t>(std::max<Real>(1, std::floor(box.lx() / r0)));
    const auto ny = static_cast<std::int64_t>(std::max<Real>(1, std::floor(box.ly() / r0)));
    const Real wx = box.lx() / static_cast<Real>(nx), wy = box.ly() / static_cast<Real>(ny);
    auto binX = [&](Real x) { return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((x - box.xlo) / wx)), 0, nx - 1); };
    auto binY = [&](Real y) { return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((y - box.ylo) / wy)), 0, ny - 1); };
    const auto nbins = static_cast<std::size_t>(nx * ny);
    // Counting sort (stable: id order inside each bin). The counts go two slots up, so that
    // after the prefix sum and the fill binStart_[bin] and binStart_[bin + 1] bound each bin.
    binStart_.assign(nbins + 2, 0);
    bin_.resize(m);
    for (std::size_t a = 0; a < m; ++a) {
        bin_[a] = {static_cast<std::int32_t>(binX(pos_[a].x)), static_cast<std::int32_t>(binY(pos_[a].y))};
        ++binStart_[static_cast<std::size_t>(bin_[a].y * nx + bin_[a].x) + 2];
    }
    for (std::size_t b = 2; b < nbins + 2; ++b) binStart_[b] += binStart_[b - 1];
    binned_.resize(m);
    for (std::size_t a = 0; a < m; ++a)
        binned_[binStart_[static_cast<std::size_t>(bin_[a].y * nx + bin_[a].x) + 1]++] = static_cast<std::uint32_t>(a);
    const Real r02 = r0 * r0;
    contacts_ = 0;
    for (std::size_t a = 0; a < m; ++a) {
        const std::int64_t bx = bin_[a].x, by = bin_[a].y;
        // The neighbouring bins, each once (fewer than three bins along x repeat); bx + d is
        // in [-1, nx], so one wrap brings it into the box when x is periodic.
        std::int64_t xs[3], nxs = 0;
        for (std::int64_t d = -1; d <= 1; ++d) {
            std::int64_t x = bx + d;
            if (box.periodic) x = x < 0 ? x + nx : (x >= nx ? x - nx : x);
            else if (x < 0 || x >= nx) continue;
            if (std::find(xs, xs + nxs, x) == xs + nxs) xs[nxs++] = x;
        }
        std::sort(xs, xs + nxs);
        for (std::int64_t y = std::max<std::int64_t>(0, by - 1); y <= std::min(ny - 1, by + 1); ++y)
            for (std::int64_t t = 0; t < nxs; ++t) {
                const auto bin = static_cast<std::size_t>(y * nx + xs[t]);
                for (std::uint32_t s = binStart_[bin]; s < binStart_[bin + 1]; ++s) {
                    const std::uint32_t b = binned_[s];
                    if (b <= a || cellOf_[b] == cellOf_[a]) continue;
                    const Vec2 d = box.minimumImage(pos_[a] - pos_[b]);
                    const Real r2 = norm2(d);
                    if (r2 >= r02 || r2 <= 0) continue;
                    const Real g = law_.factor(r2);
                    const Real sum = mass_[a] + mass_[b];
                    acc_[a] = acc_[a] + (g * 2 * mass_[b] / sum) * d;
                    acc_[b] = acc_[b] - (g * 2 * mass_[a] / sum) * d;
                    ++contacts_;
                }
            }
    }
    for (std::size_t a = 0; a < m; ++a) {
        const std::uint32_t i = ctx.indexOfId[static_cast<std::size_t>(idOf_[a])];
        out.push_back({i, acc_[a].x, acc_[a].y});
    }
}

}  // namespace rbcsph::coupling
