// The cell's wrong-side count (analysis::CellTracker::measure, CellMetrics::wrongSide), which
// the guard 'fluid crossed the membrane' of the cell case stops on (scenario/cell_case.cpp): a
// crafted state with known offenders, the cell straddling the periodic seam so that the
// minimum image is exercised too. The count is exact (an integer): no tolerance.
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
