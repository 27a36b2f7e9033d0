// The cell metrics (analysis::CellTracker::measure). The wrong-side count
// (CellMetrics::wrongSide), which the guard 'fluid crossed the membrane' of the cell case
// stops on (scenario/cells.cpp): a crafted state with known offenders, the cell straddling
// the periodic seam so that the minimum image is exercised too; the count is exact (an
// integer): no tolerance. The axes: those of the enclosed area, whatever the point spacing.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/cell_metrics.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

using namespace rbcsph;

namespace {
struct CraftedCell {
    Box box{0.0, 12e-6, 0.0, 7e-6};
    ParticleSet ps;
    std::vector<std::uint32_t> indexOfId;
    static constexpr std::size_t kRing = 88;
    static constexpr Real kRadius = 2e-6;
    const Vec2 centre{0.5e-6, 3.5e-6};  // the circle reaches x = -1.5 um: across the seam

    CraftedCell() {
        // Membrane ids 0..87 on a circle, wrapped into the box.
        for (std::size_t k = 0; k < kRing; ++k) {
            const Real t = 2 * M_PI * static_cast<Real>(k) / static_cast<Real>(kRing);
            add({box.wrapX(centre.x + kRadius * std::cos(t)), centre.y + kRadius * std::sin(t)}, Phase::Membrane);
        }
    }
    void add(Vec2 r, Phase ph) {
        ParticleInit p;
        p.r = r;
        p.rho = 1000;
        p.rho0 = 1000;
        p.mass = 1e-12;
        p.phase = ph;
        p.id = static_cast<std::int64_t>(ps.size());
        indexOfId.push_back(static_cast<std::uint32_t>(ps.add(p)));
    }
    int wrongSide() {
        analysis::CellTracker tracker(0, kRing, 3.5e-6);
        return tracker.measure(ps, box, indexOfId).wrongSide;
    }
};
}  // namespace

TEST(CellMetrics, AStateWithEveryFluidParticleOnItsSideCountsNone) {
    CraftedCell c;
    c.add({c.centre.x, c.centre.y}, Phase::Cytoplasm);
    c.add({c.box.wrapX(c.centre.x - 1e-6), c.centre.y}, Phase::Cytoplasm);  // inside, across the seam
    c.add({6e-6, 3.5e-6}, Phase::Plasma);
    c.add({c.box.wrapX(c.centre.x - 2.5e-6), c.centre.y}, Phase::Plasma);  // just outside, across the seam
    c.add({c.centre.x + 0.5e-6, c.centre.y}, Phase::Wall);                  // walls are not counted
    EXPECT_EQ(c.wrongSide(), 0);
}

TEST(CellMetrics, PlasmaInsideAndCytoplasmOutsideAreEachCounted) {
    CraftedCell c;
    c.add({c.centre.x, c.centre.y}, Phase::Cytoplasm);                    // right side
    c.add({c.centre.x + 1e-6, c.centre.y}, Phase::Plasma);                // inside: wrong
    c.add({c.box.wrapX(c.centre.x - 1.9e-6), c.centre.y}, Phase::Plasma);  // inside, across the seam: wrong
    c.add({8e-6, 1e-6}, Phase::Cytoplasm);                                // outside: wrong
    c.add({6e-6, 3.5e-6}, Phase::Plasma);                                 // right side
    EXPECT_EQ(c.wrongSide(), 3);
}

// The cell's axes are those of the enclosed area, not of the membrane particles: a 6 x 2 um
// rectangle tilted by 20 deg, traced by 88 points that crowd the left half of its lower side
// and the right half of its upper side (as tank-treading crowds a membrane skew-symmetrically;
// the polygon is still the rectangle), measures 20 deg, 6 um and 2 um to round-off. The
// moments of the points themselves lean with the crowding (the old definition: off by more
// than a degree here, checked below so that the test tells the two apart).
TEST(CellMetrics, AxesAreThoseOfTheEnclosedAreaWhateverThePointSpacing) {
    const Box box{0.0, 12e-6, 0.0, 7e-6};
    const Real a = 3e-6, b = 1e-6, tilt = 20.0 * M_PI / 180.0;
    const Vec2 centre{6e-6, 3.5e-6};
    std::vector<Vec2> local;  // counter-clockwise from the lower left corner
    auto segment = [&](Vec2 p, Vec2 q, int n) {  // n points from p (included) towards q
        for (int k = 0; k < n; ++k) local.push_back(p + (static_cast<Real>(k) / n) * (q - p));
    };
    segment({-a, -b}, {0, -b}, 30);
    segment({0, -b}, {a, -b}, 10);
    segment({a, -b}, {a, b}, 6);
    segment({a, b}, {0, b}, 30);
    segment({0, b}, {-a, b}, 6);
    segment({-a, b}, {-a, -b}, 6);
    std::vector<Vec2> ring;
    for (const Vec2& p : local)
        ring.push_back(centre + Vec2{std::cos(tilt) * p.x - std::sin(tilt) * p.y, std::sin(tilt) * p.x + std::cos(tilt) * p.y});
    ASSERT_EQ(ring.size(), 88U);
    ParticleSet ps;
    std::vector<std::uint32_t> indexOfId;
    for (std::size_t k = 0; k < ring.size(); ++k) {
        ParticleInit p;
        p.r = ring[k];
        p.rho = 1000;
        p.rho0 = 1000;
        p.mass = 1e-12;
        p.phase = Phase::Membrane;
        p.id = static_cast<std::int64_t>(k);
        indexOfId.push_back(static_cast<std::uint32_t>(ps.add(p)));
    }
    analysis::CellTracker tracker(0, ring.size(), 3.5e-6);
    const auto m = tracker.measure(ps, box, indexOfId);
    EXPECT_NEAR(m.inclination, tilt, 1e-12);  // round-off of the corner placement (~1e-16 rad)
    EXPECT_NEAR(m.length, 2 * a, 1e-18);
    EXPECT_NEAR(m.width, 2 * b, 1e-18);
    EXPECT_NEAR(m.area, 4 * a * b, 1e-24);
    // The points' own moments (about their mean) would not give the tilt.
    Vec2 mean{};
    for (const Vec2& r : ring) mean += r;
    mean = mean / static_cast<Real>(ring.size());
    Real sxx = 0, syy = 0, sxy = 0;
    for (const Vec2& r : ring) {
        sxx += (r.x - mean.x) * (r.x - mean.x);
        syy += (r.y - mean.y) * (r.y - mean.y);
        sxy += (r.x - mean.x) * (r.y - mean.y);
    }
    EXPECT_GT(std::fabs(0.5 * std::atan2(2 * sxy, sxx - syy) - tilt), 1.0 * M_PI / 180.0);
}
