#include "scenario/fluids.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace rbcsph::scenario {

namespace {
std::string regionKey(std::size_t k, const char* name) { return "region[" + std::to_string(k) + "]." + name; }

bool inside(const RegionSpec& r, Real x, Real y) noexcept {
    return x >= r.lo.x && x < r.hi.x && y >= r.lo.y && y < r.hi.y;
}

/// Lattice sites (i + 1/2) dx, (j + 1/2) dx of the channel inside the region.
long long sitesInside(const RegionSpec& r, const ChannelCase& ch) {
    const auto count = [&](Real lo, Real hi, Real extent) {
        const long long n = std::llround(extent / ch.spacing);
        long long c = 0;
        for (long long i = 0; i < n; ++i) {
            const Real s = (static_cast<Real>(i) + 0.5) * ch.spacing;
            c += s >= lo && s < hi ? 1 : 0;
        }
        return c;
    };
    return count(r.lo.x, r.hi.x, ch.length) * count(r.lo.y, r.hi.y, ch.width);
}
}  // namespace

void readFluidKeys(io::Config& cfg, const ChannelCase&, FluidsSpec& f) {
    using io::Bounds;
    f.viscosity = cfg.string("time.viscosity", "implicit", {"explicit", "implicit"});
    f.tolerance = cfg.real("time.viscosity_tolerance", 1e-5, {0.0, 1.0, true, true});
    f.maxIterations = static_cast<int>(cfg.integer("time.viscosity_max_iterations", 500, 1, 1'000'000));
    const std::size_t n = cfg.tableCount("region");
    f.regions.clear();
    for (std::size_t k = 0; k < n; ++k) {
        RegionSpec r;
        r.shape = cfg.string(regionKey(k, "shape"), "box", {"box"});
        r.lo = cfg.requiredVec2(regionKey(k, "lo"));
        r.hi = cfg.requiredVec2(regionKey(k, "hi"));
        r.density = cfg.requiredReal(regionKey(k, "density"), Bounds::positive());
        r.viscosity = cfg.requiredReal(regionKey(k, "viscosity"), Bounds::positive());
        f.regions.push_back(r);
    }
}

void checkFluidKeys(const io::Config& cfg, const ChannelCase& ch, const FluidsSpec& f) {
    // Round-off in a corner written as a multiple of the spacing is not "outside".
    const Real eps = 1e-9 * std::max(ch.length, ch.width);
    for (std::size_t k = 0; k < f.regions.size(); ++k) {
        const RegionSpec& r = f.regions[k];
        if (!(r.lo.x < r.hi.x && r.lo.y < r.hi.y))
            cfg.fail(regionKey(k, "hi"), "must be above and to the right of region.lo (an empty box)");
        char box[128];
        std::snprintf(box, sizeof box, "[0, %.4g] x [0, %.4g] m (domain.length x domain.width)", ch.length, ch.width);
        if (r.lo.x < -eps || r.lo.y < -eps)
            cfg.fail(regionKey(k, "lo"), std::string("the region reaches outside the channel ") + box);
        if (r.hi.x > ch.length + eps || r.hi.y > ch.width + eps)
            cfg.fail(regionKey(k, "hi"), std::string("the region reaches outside the channel ") + box);
        if (sitesInside(r, ch) == 0)
            cfg.fail(regionKey(k, "lo"), "the region holds no lattice site (sites at (i + 1/2) fluid.spacing)");
        for (std::size_t m = 0; m < k; ++m) {
            const RegionSpec& o = f.regions[m];
            if (r.lo.x < o.hi.x && o.lo.x < r.hi.x && r.lo.y < o.hi.y && o.lo.y < r.hi.y)
                cfg.fail(regionKey(k, "lo"), "the region overlaps region " + std::to_string(m) +
                                                 " (the [[region]] tables are numbered from 0)");
        }
    }
}

void applyFluids(const FluidsSpec& f, const ChannelCase& ch, ParticleSet& ps, sim::SimulationParams& p) {
    p.viscousStep = f.implicit() ? sim::ViscousStep::Implicit : sim::ViscousStep::Explicit;
    p.viscousSolver.tolerance = f.tolerance;
    p.viscousSolver.maxIterations = f.maxIterations;
    const Real dx = ch.spacing;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const bool wall = ps.phaseOf(i) == Phase::Wall;
        for (const RegionSpec& r : f.regions) {
            // A fluid site takes the material of the region holding it; a wall particle, that of
            // a region whose edge lies on its wall (it holds the row of sites next to the wall)
            // and which spans its x: walls carry the material of the fluid they bound.
            const Real x = ps.x[i];
            const bool below = ps.y[i] < 0;
            const bool takes = !wall ? inside(r, x, ps.y[i])
                                     : x >= r.lo.x && x < r.hi.x &&
                                           (below ? r.lo.y < 0.5 * dx : r.hi.y > ch.width - 0.5 * dx);
            if (!takes) continue;
            ps.rho0[i] = r.density;
            ps.rho[i] = r.density;
            ps.mu[i] = r.viscosity;
            ps.mass[i] = r.density * dx * dx;
            break;
        }
    }
}

std::optional<analysis::LayeredChannel> layeredChannel(const FluidsSpec& f, const ChannelCase& ch) {
    const Real eps = 1e-9 * ch.length;
    std::vector<RegionSpec> rs = f.regions;
    for (const RegionSpec& r : rs)
        if (r.lo.x > eps || r.hi.x < ch.length - eps) return std::nullopt;
    std::sort(rs.begin(), rs.end(), [](const RegionSpec& a, const RegionSpec& b) { return a.lo.y < b.lo.y; });
    std::vector<analysis::Layer> layers;
    const auto add = [&](Real top, Real mu, Real rho) {
        if (top > (layers.empty() ? 0.0 : layers.back().top)) layers.push_back({top, mu, rho * ch.bodyForce});
    };
    for (const RegionSpec& r : rs) {
        add(r.lo.y, ch.viscosity, ch.density);  // plasma below the region
        add(r.hi.y, r.viscosity, r.density);
    }
    add(ch.width, ch.viscosity, ch.density);
    return analysis::LayeredChannel(layers, ch.bottomVelocity, ch.topVelocity);
}

std::pair<Real, Real> kinematicViscosityRange(const FluidsSpec& f, const ChannelCase& ch) {
    Real lo = ch.viscosity / ch.density, hi = lo;
    for (const RegionSpec& r : f.regions) {
        lo = std::min(lo, r.viscosity / r.density);
        hi = std::max(hi, r.viscosity / r.density);
    }
    return {lo, hi};
}

}  // namespace rbcsph::scenario
