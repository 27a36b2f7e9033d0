#include "analysis/discretisation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <queue>

#include "core/error.hpp"

namespace rbcsph::analysis {

namespace {

constexpr auto kWallPhase = static_cast<std::int32_t>(Phase::Wall);

/// The nearest particle to a point, among those within the cell list's cutoff.
struct Nearest {
    Real d2 = std::numeric_limits<Real>::infinity();  ///< squared distance (m^2); infinite: none
    bool wall = false;                                ///< the nearest one is a wall particle
    Real fluidD2 = std::numeric_limits<Real>::infinity();  ///< the nearest non-wall particle's (m^2)
};

/// Point queries on a CellList (its cells are at least `cutoff` wide, so the 3 x 3 cells
/// around a point hold every particle within the cutoff).
class PointSearch {
public:
    PointSearch(const ParticleSet& ps, const neighbor::CellList& cells)
        : ps_(ps), cells_(cells), box_(cells.box()), csx_(box_.lx() / cells.nx()), csy_(box_.ly() / cells.ny()),
          rc2_(cells.cutoff() * cells.cutoff()) {}

    /// Nearest particle to (px, py) within the cutoff, `skip` excluded (a particle's own index,
    /// or size() for none).
    Nearest nearest(Real px, Real py, std::size_t skip) const {
        const int nx = cells_.nx(), ny = cells_.ny();
        const int cx = std::clamp(static_cast<int>(std::floor((px - box_.xlo) / csx_)), 0, nx - 1);
        const int cy = std::clamp(static_cast<int>(std::floor((py - box_.ylo) / csy_)), 0, ny - 1);
        const auto& start = cells_.cellStart();
        const auto& order = cells_.order();
        Nearest best;
        best.d2 = rc2_;
        bool found = false;
        std::uint32_t bestIndex = 0;
        for (int oy = -1; oy <= 1; ++oy) {
            const int ky = cy + oy;
            if (ky < 0 || ky >= ny) continue;
            for (int ox = -1; ox <= 1; ++ox) {
                int kx = cx + ox;
                Real shift = 0;  // added to x_j: the periodic image
                if (kx < 0 || kx >= nx) {
                    if (!box_.periodic) continue;
                    shift = kx < 0 ? -box_.lx() : box_.lx();
                    kx = kx < 0 ? kx + nx : kx - nx;
                }
                const auto c = static_cast<std::size_t>(ky) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(kx);
                for (std::uint32_t s = start[c]; s < start[c + 1]; ++s) {
                    const std::uint32_t j = order[s];
                    if (j == skip) continue;
                    const Real dx = px - (ps_.x[j] + shift), dy = py - ps_.y[j];
                    const Real d2 = dx * dx + dy * dy;
                    if (ps_.phase[j] != kWallPhase && d2 < best.fluidD2) best.fluidD2 = d2;
                    // Ties go to the smaller index, so the answer does not depend on the visiting order.
                    if (d2 < best.d2 || (d2 == best.d2 && found && j < bestIndex)) {
                        best.d2 = d2;
                        best.wall = ps_.phase[j] == kWallPhase;
                        bestIndex = j;
                        found = true;
                    }
                }
            }
        }
        if (!found) best.d2 = std::numeric_limits<Real>::infinity();
        return best;
    }
    const Box& box() const noexcept { return box_; }

private:
    const ParticleSet& ps_;
    const neighbor::CellList& cells_;
    Box box_;
    Real csx_, csy_, rc2_;
};

/// The largest distance from a point of the fluid region to its nearest particle (m), by branch
/// and bound: a square of half-side s around a point p holds no point farther than
/// d(p) + s sqrt(2) from its nearest particle (d has slope at most 1), so only squares whose
/// bound beats the best value found so far are split, largest bound first, until no bound
/// is more than `tol` above it.
Real largestEmptyDisc(const PointSearch& search, Real dx, Real tol) {
    const Box& box = search.box();
    const Real g = 0.5 * dx;  // the first grid: 4 points per lattice cell
    const auto nx = static_cast<long long>(std::ceil(box.lx() / g));
    const auto ny = static_cast<long long>(std::ceil(box.ly() / g)) + 1;
    struct Square {
        Real bound, x, y, half;
        bool operator<(const Square& o) const noexcept {
            // Largest bound first; ties by position, so the order is fixed.
            if (bound != o.bound) return bound < o.bound;
            if (y != o.y) return y > o.y;
            return x > o.x;
        }
    };
    const std::size_t none = std::numeric_limits<std::size_t>::max();
    Real best = 0;
    // d(p) for a point of the fluid region, or -1 outside it (nearest is a wall, or nothing
    // within the cutoff, or outside a closed box). `margin`: how much nearer p's nearest wall
    // particle is than its nearest fluid particle (m; 0 when the nearest is fluid). Both
    // distances have slope at most 1, so a square of circumradius r around p holds only points
    // nearer a wall when margin > 2 r: nothing of the fluid region there (the solid inside a
    // circle or beyond a closed box's walls, which would otherwise be split without end).
    auto value = [&](Real px, Real py, Real& d, Real& margin) {
        margin = 0;
        if (box.periodic) px = box.wrapX(px);
        else if (px < box.xlo || px > box.xhi) { d = -1; return false; }
        if (py < box.ylo || py > box.yhi) { d = -1; return false; }
        const Nearest n = search.nearest(px, py, none);
        if (!std::isfinite(n.d2)) { d = -1; return false; }
        d = std::sqrt(n.d2);
        if (n.wall) margin = std::isfinite(n.fluidD2) ? std::sqrt(n.fluidD2) - d : std::numeric_limits<Real>::infinity();
        return !n.wall;
    };
    std::vector<Square> first;
    first.reserve(static_cast<std::size_t>(nx * ny));
    for (long long b = 0; b < ny; ++b)
        for (long long a = 0; a < nx; ++a) {
            const Real px = box.xlo + static_cast<Real>(a) * g, py = box.ylo + static_cast<Real>(b) * g;
            Real d = 0, margin = 0;
            const bool fluid = value(px, py, d, margin);
            if (fluid) best = std::max(best, d);
            // A square around a point outside the region may still hold points of it (near the
            // fluid-wall bisector); its bound uses the distance to the nearest particle alone.
            const Real r = 0.5 * g * std::numbers::sqrt2;
            if (d >= 0 && margin <= 2 * r) first.push_back({d + r, px, py, 0.5 * g});
        }
    std::priority_queue<Square> queue(std::less<Square>{}, std::move(first));
    while (!queue.empty()) {
        const Square sq = queue.top();
        if (sq.bound <= best + tol) break;  // no square left can beat best by more than tol
        queue.pop();
        const Real h = 0.5 * sq.half;
        for (int k = 0; k < 4; ++k) {
            const Real px = sq.x + (k & 1 ? h : -h), py = sq.y + (k & 2 ? h : -h);
            Real d = 0, margin = 0;
            const bool fluid = value(px, py, d, margin);
            if (fluid) best = std::max(best, d);
            if (d >= 0 && margin <= 2 * h * std::numbers::sqrt2) {
                const Real bound = d + h * std::numbers::sqrt2;
                if (bound > best + tol) queue.push({bound, px, py, h});
            }
        }
    }
    return best;
}

}  // namespace

Real percentile(std::vector<Real>& v, Real q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const Real pos = q / 100 * static_cast<Real>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<Real>(lo));
}

DiscretisationQuality measureDiscretisation(const ParticleSet& ps, const neighbor::CellList& cells, Real dx) {
    RBCSPH_CHECK_GT(dx, 0.0);
    RBCSPH_CHECK_EQ(cells.order().size(), ps.size());
    DiscretisationQuality q;
    const PointSearch search(ps, cells);
    const Real cutoff = cells.cutoff();

    std::vector<Real> nn;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const Phase ph = ps.phaseOf(i);
        if (ph != Phase::Plasma && ph != Phase::Cytoplasm) continue;
        const Nearest n = search.nearest(ps.x[i], ps.y[i], i);
        nn.push_back((std::isfinite(n.d2) ? std::sqrt(n.d2) : cutoff) / dx);
    }
    q.fluidCount = nn.size();
    if (!nn.empty()) {
        q.nnMin = *std::min_element(nn.begin(), nn.end());
        q.nnP1 = percentile(nn, 1);
        q.nnMedian = percentile(nn, 50);
    }
    q.emptyDisc = largestEmptyDisc(search, dx, kEmptyDiscTolerance * dx) / dx;

    for (std::size_t k = 0; k < kDensityPhases.size(); ++k) {
        std::vector<Real> dev;
        Real sum = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            if (ps.phaseOf(i) != kDensityPhases[k]) continue;
            const Real e = ps.rho[i] / ps.rho0[i] - 1.0;
            dev.push_back(std::fabs(e));
            sum += e;
        }
        PhaseDensity& d = q.density[k];
        d.count = dev.size();
        if (dev.empty()) continue;
        d.max = *std::max_element(dev.begin(), dev.end());
        d.mean = sum / static_cast<Real>(dev.size());
        d.p99 = percentile(dev, 99);
    }
    return q;
}

std::vector<std::string> thresholdViolations(const DiscretisationQuality& q, const DiscretisationThresholds& t) {
    std::vector<std::string> out;
    char b[160];
    if (q.fluidCount > 0 && q.nnP1 < t.nnP1Min) {
        std::snprintf(b, sizeof b, "nearest-neighbour 1st percentile %.3g dx < %.3g dx", q.nnP1, t.nnP1Min);
        out.emplace_back(b);
    }
    if (q.fluidCount > 0 && q.nnMin < t.nnMin) {
        std::snprintf(b, sizeof b, "nearest-neighbour minimum %.3g dx < %.3g dx", q.nnMin, t.nnMin);
        out.emplace_back(b);
    }
    if (q.emptyDisc > t.emptyDiscMax) {
        std::snprintf(b, sizeof b, "largest empty disc %.3g dx > %.3g dx", q.emptyDisc, t.emptyDiscMax);
        out.emplace_back(b);
    }
    for (std::size_t k = 0; k < kDensityPhases.size(); ++k) {
        const PhaseDensity& d = q.density[k];
        if (d.count == 0) continue;
        const std::string name(phaseName(kDensityPhases[k]));
        if (d.p99 > t.densityP99Max) {
            std::snprintf(b, sizeof b, "%s density deviation 99th percentile %.3g %% > %.3g %%", name.c_str(),
                          100 * d.p99, 100 * t.densityP99Max);
            out.emplace_back(b);
        }
        if (d.max > t.densityMaxMax) {
            std::snprintf(b, sizeof b, "%s density deviation maximum %.3g %% > %.3g %%", name.c_str(), 100 * d.max,
                          100 * t.densityMaxMax);
            out.emplace_back(b);
        }
    }
    return out;
}

DiscretisationQuality worstOf(const DiscretisationQuality& a, const DiscretisationQuality& b) {
    if (a.fluidCount == 0) return b;
    if (b.fluidCount == 0) return a;
    DiscretisationQuality w;
    w.fluidCount = std::max(a.fluidCount, b.fluidCount);
    w.nnMin = std::min(a.nnMin, b.nnMin);
    w.nnP1 = std::min(a.nnP1, b.nnP1);
    w.nnMedian = std::min(a.nnMedian, b.nnMedian);
    w.emptyDisc = std::max(a.emptyDisc, b.emptyDisc);
    for (std::size_t k = 0; k < w.density.size(); ++k) {
        const PhaseDensity &x = a.density[k], &y = b.density[k];
        PhaseDensity& d = w.density[k];
        d.count = std::max(x.count, y.count);
        d.p99 = std::max(x.p99, y.p99);
        d.max = std::max(x.max, y.max);
        d.mean = std::fabs(x.mean) >= std::fabs(y.mean) ? x.mean : y.mean;
    }
    return w;
}

}  // namespace rbcsph::analysis
