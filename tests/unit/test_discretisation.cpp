// The discretisation-quality diagnostic (analysis/discretisation.hpp, issue 17) on states whose
// answers are known by hand: a square lattice of spacing dx between wall rows (nearest
// neighbour dx; largest empty disc dx/sqrt 2, at the centre of a lattice square), holes of
// known size, a clump of known separation, a known density field, and a closed box walled on
// all four sides (no channel assumed). Distances are exact up to round-off except the empty
// disc, which is found to within kEmptyDiscTolerance dx below its exact value (the tolerance
// of the branch and bound, analysis/discretisation.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/discretisation.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/cell_list.hpp"

using namespace rbcsph;

namespace {

constexpr Real kDx = 0.2e-6;
constexpr Real kRho0 = 1025;
constexpr int kLayers = 3;  // wall rows (ceil(2h/dx) for h = 1.3 dx)

struct Lattice {
    Box box;
    ParticleSet ps;
    /// nx x ny fluid sites at ((i + 1/2) dx, (j + 1/2) dx), wall rows below and above; closed:
    /// wall columns left and right too, and no periodic wrap.
    Lattice(int nx, int ny, bool closed = false) {
        const int wx = closed ? kLayers : 0;
        box = Box{-wx * kDx, (nx + wx) * kDx, -kLayers * kDx, (ny + kLayers) * kDx, !closed};
        for (int j = -kLayers; j < ny + kLayers; ++j)
            for (int i = -wx; i < nx + wx; ++i) {
                const bool wall = j < 0 || j >= ny || i < 0 || i >= nx;
                add({(i + 0.5) * kDx, (j + 0.5) * kDx}, wall ? Phase::Wall : Phase::Plasma);
            }
    }
    void add(Vec2 r, Phase ph) {
        ParticleInit p;
        p.r = r;
        p.rho = kRho0;
        p.rho0 = kRho0;
        p.mass = kRho0 * kDx * kDx;
        p.phase = ph;
        p.id = static_cast<std::int64_t>(ps.size());
        ps.add(p);
    }
    /// Index of the site nearest to (i + 1/2, j + 1/2) dx.
    std::size_t site(int i, int j) const {
        for (std::size_t k = 0; k < ps.size(); ++k)
            if (std::fabs(ps.x[k] - (i + 0.5) * kDx) < 1e-3 * kDx && std::fabs(ps.y[k] - (j + 0.5) * kDx) < 1e-3 * kDx)
                return k;
        ADD_FAILURE() << "no site " << i << ", " << j;
        return 0;
    }
    void remove(const std::vector<std::size_t>& which) {
        ParticleSet out;
        for (std::size_t k = 0; k < ps.size(); ++k) {
            bool drop = false;
            for (std::size_t w : which) drop = drop || w == k;
            if (drop) continue;
            ParticleInit p;
            p.r = ps.pos(k);
            p.rho = ps.rho[k];
            p.rho0 = ps.rho0[k];
            p.mass = ps.mass[k];
            p.phase = ps.phaseOf(k);
            p.id = static_cast<std::int64_t>(out.size());
            out.add(p);
        }
        ps = std::move(out);
    }
    analysis::DiscretisationQuality measure() const {
        neighbor::CellList cells;
        cells.build(box, 2.6 * kDx, ps.x, ps.y);  // the kernel support 2h, h = 1.3 dx
        return analysis::measureDiscretisation(ps, cells, kDx);
    }
};

const Real kHalfDiagonal = 1 / std::numbers::sqrt2;

}  // namespace

TEST(Discretisation, PercentileInterpolatesLinearlyAsNumpy) {
    // numpy.percentile([4, 1, 3, 2], 50) = 2.5; of 0..100 the q-th percentile is q.
    std::vector<Real> v{4, 1, 3, 2};
    EXPECT_DOUBLE_EQ(analysis::percentile(v, 50), 2.5);
    std::vector<Real> r;
    for (int k = 100; k >= 0; --k) r.push_back(k);
    EXPECT_DOUBLE_EQ(analysis::percentile(r, 1), 1.0);
    EXPECT_DOUBLE_EQ(analysis::percentile(r, 99), 99.0);
    std::vector<Real> none;
    EXPECT_EQ(analysis::percentile(none, 50), 0.0);
}

TEST(Discretisation, APerfectLatticeHasSpacingDxAndDiscsOfHalfItsDiagonal) {
    const Lattice l(20, 15);
    const auto q = l.measure();
    EXPECT_EQ(q.fluidCount, 300u);
    EXPECT_NEAR(q.nnMin, 1.0, 1e-12);
    EXPECT_NEAR(q.nnP1, 1.0, 1e-12);
    EXPECT_NEAR(q.nnMedian, 1.0, 1e-12);
    // The centre of a lattice square, dx/sqrt 2 from its four corners; nothing farther.
    EXPECT_LE(q.emptyDisc, kHalfDiagonal + 1e-12);
    EXPECT_GE(q.emptyDisc, kHalfDiagonal - analysis::kEmptyDiscTolerance);
    EXPECT_EQ(q.density[0].count, 300u);
    EXPECT_EQ(q.density[0].max, 0.0);
    EXPECT_EQ(q.density[1].count, 0u);
    EXPECT_TRUE(analysis::thresholdViolations(q, {}).empty());
}

TEST(Discretisation, AClosedBoxWalledOnFourSidesIsMeasuredWithoutAChannel) {
    // No periodic wrap, walls left and right as well: the fluid region is found from the
    // particles alone; the box's empty margins (none here) and the walls' outside are not fluid.
    const Lattice l(12, 12, true);
    const auto q = l.measure();
    EXPECT_EQ(q.fluidCount, 144u);
    EXPECT_NEAR(q.nnMin, 1.0, 1e-12);
    EXPECT_LE(q.emptyDisc, kHalfDiagonal + 1e-12);
    EXPECT_GE(q.emptyDisc, kHalfDiagonal - analysis::kEmptyDiscTolerance);
}

TEST(Discretisation, TheEmptyInsideOfASolidCircleIsNotFluid) {
    // A closed box of fluid around a solid circle laid as Taylor-Couette's inner cylinder is:
    // three rings of wall sites (2 dx < r <= 5 dx from the centre) and nothing inside r = 2 dx.
    // Every point of that inside is nearer a wall particle than any fluid one, so it is not the
    // fluid region, and the lattice's disc dx/sqrt 2 is still the largest. (Before the squares
    // there were discarded as all-wall, the search split the band within the cutoff of the
    // walls without end: gigabytes in a second on cases/taylor_couette.toml.)
    Lattice l(24, 24, true);
    std::vector<std::size_t> inside;
    for (std::size_t k = 0; k < l.ps.size(); ++k) {
        const Real r = std::hypot(l.ps.x[k] - 12 * kDx, l.ps.y[k] - 12 * kDx);
        if (r <= 2 * kDx) inside.push_back(k);
        else if (r <= 5 * kDx) l.ps.phase[k] = static_cast<std::int32_t>(Phase::Wall);
    }
    l.remove(inside);
    const auto q = l.measure();
    EXPECT_LE(q.emptyDisc, kHalfDiagonal + 1e-12);
    EXPECT_GE(q.emptyDisc, kHalfDiagonal - analysis::kEmptyDiscTolerance);
    EXPECT_NEAR(q.nnMin, 1.0, 1e-12);
}

TEST(Discretisation, AHoleOfOneSiteIsADiscOfOneSpacing) {
    Lattice l(20, 15);
    l.remove({l.site(10, 7)});
    const auto q = l.measure();
    // The empty site is dx from its four neighbours (and farther from the rest).
    EXPECT_LE(q.emptyDisc, 1.0 + 1e-12);
    EXPECT_GE(q.emptyDisc, 1.0 - analysis::kEmptyDiscTolerance);
    EXPECT_NEAR(q.nnMin, 1.0, 1e-12);  // every remaining particle still has a neighbour at dx
}

TEST(Discretisation, AHoleOfThreeByThreeSitesIsADiscOfTwoSpacings) {
    Lattice l(20, 15);
    std::vector<std::size_t> hole;
    for (int j = 6; j <= 8; ++j)
        for (int i = 9; i <= 11; ++i) hole.push_back(l.site(i, j));
    l.remove(hole);
    const auto q = l.measure();
    // The centre site (10, 7) is 2 dx from (8, 7), (12, 7), (10, 5), (10, 9); off the centre
    // the nearest particle is closer (e.g. 1.58 dx from (0.5, 0.5) dx off it).
    EXPECT_LE(q.emptyDisc, 2.0 + 1e-12);
    EXPECT_GE(q.emptyDisc, 2.0 - analysis::kEmptyDiscTolerance);
    const auto v = analysis::thresholdViolations(q, {});
    ASSERT_EQ(v.size(), 1u);
    EXPECT_NE(v[0].find("empty disc"), std::string::npos) << v[0];
}

TEST(Discretisation, AHoleAgainstTheWallIsMeasured) {
    // The bottom fluid row's site (5, 0) removed: its position is dx from its fluid neighbours
    // (4, 0), (6, 0), (5, 1) and from the wall particle (5, -1). It belongs to the fluid region
    // a little above it: the point (5 + 1/2, 1/2 + e) dx is nearest to fluid; the largest disc in
    // the region is the site's own, within the tolerance (the bisector with the wall runs
    // through it).
    Lattice l(20, 15);
    l.remove({l.site(5, 0)});
    const auto q = l.measure();
    EXPECT_LE(q.emptyDisc, 1.0 + 1e-12);
    EXPECT_GE(q.emptyDisc, 1.0 - analysis::kEmptyDiscTolerance);
}

TEST(Discretisation, AClumpShowsInTheMinimumNotInTheMedian) {
    Lattice l(20, 15);
    // Site (10, 7) moved 0.7 dx towards (11, 7): the two are 0.3 dx apart.
    const std::size_t k = l.site(10, 7);
    l.ps.x[k] += 0.7 * kDx;
    const auto q = l.measure();
    EXPECT_NEAR(q.nnMin, 0.3, 1e-9);
    EXPECT_NEAR(q.nnMedian, 1.0, 1e-12);
    // 300 particles, two of them at 0.3 dx: the 1st percentile (position 2.99 of 0..299 in
    // the sorted distances) lies between the 3rd and 4th smallest. (9, 7) lost its neighbour
    // at dx along x but keeps (9, 6) and (9, 8) at dx: every other distance is dx.
    EXPECT_NEAR(q.nnP1, 1.0, 1e-9);
    const auto v = analysis::thresholdViolations(q, {});
    ASSERT_EQ(v.size(), 1u);
    EXPECT_NE(v[0].find("nearest-neighbour minimum 0.3"), std::string::npos) << v[0];
}

TEST(Discretisation, AFluidParticleOnAMembraneParticleIsAClump) {
    // The membrane counts as a neighbour of the fluid (it is not measured itself).
    Lattice l(20, 15);
    l.add({10.5 * kDx + 0.1 * kDx, 7.5 * kDx}, Phase::Membrane);
    const auto q = l.measure();
    EXPECT_EQ(q.fluidCount, 300u);
    EXPECT_NEAR(q.nnMin, 0.1, 1e-9);
}

TEST(Discretisation, DensityDeviationsPerPhaseArePercentilesMaximaAndSignedMeans) {
    Lattice l(20, 15);
    // Plasma: rho/rho0 - 1 = k/1000 for the k-th fluid particle (k = 0..299); cytoplasm: ten
    // particles at -2 %, the membrane none.
    std::size_t k = 0;
    for (std::size_t i = 0; i < l.ps.size(); ++i)
        if (l.ps.phaseOf(i) == Phase::Plasma) l.ps.rho[i] = kRho0 * (1 + static_cast<Real>(k++) / 1000);
    for (int c = 0; c < 10; ++c) {
        l.add({(0.5 + 2 * c) * kDx, 20 * kDx}, Phase::Cytoplasm);  // above the top wall: not fluid
        l.ps.rho.back() = 0.98 * kRho0;
    }
    l.box.yhi = 21 * kDx;
    const auto q = l.measure();
    const auto& p = q.density[0];
    EXPECT_EQ(p.count, 300u);
    // numpy: position 0.99 * 299 = 296.01 between 0.296 and 0.297.
    EXPECT_NEAR(p.p99, 0.296 + 0.01 * 0.001, 1e-12);
    EXPECT_NEAR(p.max, 0.299, 1e-12);
    EXPECT_NEAR(p.mean, 0.1495, 1e-12);  // mean of k/1000
    const auto& c = q.density[1];
    EXPECT_EQ(c.count, 10u);
    EXPECT_NEAR(c.p99, 0.02, 1e-12);
    EXPECT_NEAR(c.max, 0.02, 1e-12);
    EXPECT_NEAR(c.mean, -0.02, 1e-12);
    EXPECT_EQ(q.density[2].count, 0u);
}

TEST(Discretisation, TheWorstOfTwoFramesTakesEachMetricAtItsWorst) {
    analysis::DiscretisationQuality a, b;
    a.fluidCount = b.fluidCount = 10;
    a.nnMin = 0.4; b.nnMin = 0.6;
    a.nnP1 = 0.9; b.nnP1 = 0.8;
    a.emptyDisc = 1.2; b.emptyDisc = 0.9;
    a.density[0] = {10, 0.01, 0.02, -0.005};
    b.density[0] = {10, 0.02, 0.01, 0.003};
    const auto w = analysis::worstOf(a, b);
    EXPECT_EQ(w.nnMin, 0.4);
    EXPECT_EQ(w.nnP1, 0.8);
    EXPECT_EQ(w.emptyDisc, 1.2);
    EXPECT_EQ(w.density[0].p99, 0.02);
    EXPECT_EQ(w.density[0].max, 0.02);
    EXPECT_EQ(w.density[0].mean, -0.005);
}
