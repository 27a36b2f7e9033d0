/// Unit tests of the geometry module (issue 12): the bodies' signed distances, nearest points,
/// normals and surface motion against closed forms or brute force; polygon checks; the walls'
/// vertical probes; wall and fluid particles laid on shapes (layers at the right depth, no gap
/// at corners or in concave parts, a plate on a lattice line laid exactly as the lattice).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "geometry/layers.hpp"
#include "geometry/shapes.hpp"
#include "geometry/walls.hpp"

namespace rbcsph::geometry {
namespace {

constexpr Real kPi = std::numbers::pi;

/// Distance from p to the curve y = f(x), x in [x0, x1], by dense sampling (brute force).
template <class F>
Real curveDistance(Vec2 p, F f, Real x0, Real x1, int samples) {
    Real best = std::numeric_limits<Real>::infinity();
    for (int k = 0; k <= samples; ++k) {
        const Real x = x0 + (x1 - x0) * k / samples;
        best = std::min(best, norm(p - Vec2{x, f(x)}));
    }
    return best;
}

TEST(Bodies, PlateDistanceNormalAndSlidingVelocity) {
    const Plate below(1.0, true, 2.5), above(3.0, false, 0.0);
    EXPECT_DOUBLE_EQ(below.signedDistance({7.0, 1.5}), 0.5) << "fluid above a plate solid below";
    EXPECT_DOUBLE_EQ(below.signedDistance({7.0, 0.25}), -0.75) << "negative in the solid";
    EXPECT_DOUBLE_EQ(above.signedDistance({0.0, 2.0}), 1.0);
    const SurfacePoint s = above.nearest({4.0, 2.0});
    EXPECT_EQ(s.point, (Vec2{4.0, 3.0}));
    EXPECT_EQ(s.normal, (Vec2{0.0, -1.0})) << "from the solid into the fluid";
    EXPECT_EQ(below.velocity({0.0, 0.0}), (Vec2{2.5, 0.0}));
    EXPECT_EQ(below.acceleration({0.0, 0.0}), (Vec2{}));
}

TEST(Bodies, CircleDistanceNormalAndRigidRotation) {
    const Circle in({1.0, 2.0}, 0.5, true, 3.0, 0.0), out({1.0, 2.0}, 0.5, false, 0.0, 0.0);
    EXPECT_NEAR(in.signedDistance({1.0, 3.0}), 0.5, 1e-15);
    EXPECT_NEAR(out.signedDistance({1.0, 3.0}), -0.5, 1e-15);
    const SurfacePoint s = in.nearest({1.0 + 3.0, 2.0 + 4.0});  // 5 from the centre
    EXPECT_NEAR(s.distance, 4.5, 1e-14);
    EXPECT_NEAR(s.point.x, 1.0 + 0.3, 1e-15);
    EXPECT_NEAR(s.point.y, 2.0 + 0.4, 1e-15);
    EXPECT_NEAR(s.normal.x, 0.6, 1e-15);
    EXPECT_NEAR(out.nearest({4.0, 6.0}).normal.x, -0.6, 1e-15) << "solid outside: the normal points inward";
    // omega x (p - c) and the centripetal -omega^2 (p - c).
    EXPECT_NEAR(in.velocity({1.0, 2.5}).x, -1.5, 1e-15);
    EXPECT_NEAR(in.velocity({1.0, 2.5}).y, 0.0, 1e-15);
    EXPECT_NEAR(in.acceleration({1.0, 2.5}).y, -4.5, 1e-15);
}

TEST(Bodies, CircleSeesItsNearestPeriodicImage) {
    const Circle c({0.1, 0.5}, 0.05, true, 0.0, 1.0);
    EXPECT_NEAR(c.signedDistance({0.95, 0.5}), 0.1, 1e-12) << "the image at x = 1.1 is 0.15 away";
}

TEST(Bodies, StenosisBumpGapAndDistanceAgainstBruteForce) {
    const Real W = 10e-6, L = 30e-6, cx = 15e-6, len = 10e-6, s = 0.4;
    const Stenosis st(W, cx, len, s, L);
    EXPECT_NEAR(st.gap(cx), W * (1 - s), 1e-18) << "the throat";
    EXPECT_NEAR(st.gap(cx + 0.5 * len), W, 1e-18) << "the bump's end";
    EXPECT_NEAR(st.gap(cx + 0.25 * len), W * (1 - s / 2), 1e-18);
    EXPECT_NEAR(st.bump(cx + L), st.bump(cx), 1e-20) << "periodic";
    std::mt19937_64 gen(12);
    std::uniform_real_distribution<Real> ux(0.0, L), uy(-1e-6, 11e-6);
    auto lower = [&](Real x) { return st.bump(x); };
    for (int k = 0; k < 200; ++k) {
        const Vec2 p{ux(gen), uy(gen)};
        const SurfacePoint n = st.nearest(p);
        const Real dLow = curveDistance(p, lower, p.x - 12e-6, p.x + 12e-6, 48000);
        const Real dUp = curveDistance(Vec2{p.x, W - p.y}, lower, p.x - 12e-6, p.x + 12e-6, 48000);
        // Brute force on a 0.5 nm sampling: it overestimates a distance d by at most
        // (0.25 nm)^2 / (2 d); within that and 1e-12 m (the search's own accuracy).
        const Real brute = std::min(dLow, dUp);
        EXPECT_NEAR(std::fabs(n.distance), brute, 1e-12 + 0.0625e-18 / (2 * brute)) << "at (" << p.x << ", " << p.y << ")";
        const bool solid = p.y < st.bump(p.x) || p.y > W - st.bump(p.x);
        EXPECT_EQ(n.distance < 0, solid);
        EXPECT_NEAR(norm(p - n.point), std::fabs(n.distance), 1e-15);
        EXPECT_NEAR(norm(n.normal), 1.0, 1e-14);
    }
}

TEST(Bodies, PolygonDistanceInsideOutsideAndOpenSeams) {
    // The unit square, solid inside.
    const Polygon sq({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true, 0.0, 0.0);
    EXPECT_NEAR(sq.signedDistance({0.5, 0.25}), -0.25, 1e-15);
    EXPECT_NEAR(sq.signedDistance({2.0, 0.5}), 1.0, 1e-15);
    EXPECT_NEAR(sq.signedDistance({2.0, 2.0}), std::sqrt(2.0), 1e-15) << "a corner: round";
    const SurfacePoint s = sq.nearest({0.5, 1.5});
    EXPECT_EQ(s.normal, (Vec2{0.0, 1.0}));
    // A channel over one period [0, 2): the vertical edges on the seams are open, so points near
    // them are as far from the walls as anywhere along the channel.
    const Polygon ch({{0, 0}, {2, 0}, {2, 1}, {0, 1}}, false, 2.0, 0.0);
    EXPECT_NEAR(ch.signedDistance({0.01, 0.5}), 0.5, 1e-15);
    EXPECT_NEAR(ch.signedDistance({1.99, 0.25}), 0.25, 1e-15);
    EXPECT_NEAR(ch.signedDistance({1.0, -0.5}), -0.5, 1e-15) << "below the channel: solid";
    EXPECT_NEAR(ch.signedDistance({2.5, 0.5}), 0.5, 1e-15) << "the next period";
}

TEST(Bodies, PolygonProblemsAreNamed) {
    EXPECT_TRUE(polygonProblem(std::vector<Vec2>{{0, 0}, {1, 0}, {0, 1}}) == std::nullopt);
    const auto few = polygonProblem(std::vector<Vec2>{{0, 0}, {1, 0}});
    ASSERT_TRUE(few);
    EXPECT_NE(few->find("at least 3"), std::string::npos) << *few;
    const auto rep = polygonProblem(std::vector<Vec2>{{0, 0}, {1, 0}, {1, 1}, {1, 0}});
    ASSERT_TRUE(rep);
    EXPECT_NE(rep->find("vertices 2 and 4"), std::string::npos) << *rep;
    const auto bow = polygonProblem(std::vector<Vec2>{{0, 0}, {1, 1}, {1, 0}, {0, 1}});  // a bow tie
    ASSERT_TRUE(bow);
    EXPECT_NE(bow->find("crosses itself"), std::string::npos) << *bow;
    const auto flat = polygonProblem(std::vector<Vec2>{{0, 0}, {1, 0}, {2, 0}});
    ASSERT_TRUE(flat);
    EXPECT_NE(flat->find("no area"), std::string::npos) << *flat;
    // Over a period: a vertex beyond it, and seams that do not match.
    EXPECT_TRUE(polygonSeamProblem(std::vector<Vec2>{{0, 0}, {2, 0}, {2, 1}, {0, 1}}, 0.0, 2.0) == std::nullopt);
    const auto beyond = polygonSeamProblem(std::vector<Vec2>{{0, 0}, {2.5, 0}, {2, 1}, {0, 1}}, 0.0, 2.0);
    ASSERT_TRUE(beyond);
    EXPECT_NE(beyond->find("outside the periodic domain"), std::string::npos) << *beyond;
    const auto mismatch = polygonSeamProblem(std::vector<Vec2>{{0, 0}, {2, 0}, {2, 1}, {0, 0.5}}, 0.0, 2.0);
    ASSERT_TRUE(mismatch);
    EXPECT_NE(mismatch->find("do not match"), std::string::npos) << *mismatch;
}

std::vector<std::unique_ptr<Body>> bodies(std::unique_ptr<Body> a, std::unique_ptr<Body> b = nullptr) {
    std::vector<std::unique_ptr<Body>> v;
    v.push_back(std::move(a));
    if (b) v.push_back(std::move(b));
    return v;
}

TEST(Walls, VerticalProbesFindTheStenosisGap) {
    const Real W = 10e-6, L = 30e-6;
    const Walls w(Box{0, L, 0, W, true}, bodies(std::make_unique<Stenosis>(W, 15e-6, 10e-6, 0.4, L)));
    const auto& st = static_cast<const Stenosis&>(w.body(0));
    for (Real x : {1e-6, 11e-6, 13.3e-6, 15e-6, 19e-6}) {
        EXPECT_NEAR(w.openHeight(x, 1e-12), st.gap(x), 1e-11) << "x = " << x;
        const auto [a, b] = w.openInterval({x, 0.5 * W}, 1e-12);
        EXPECT_NEAR(a, st.bump(x), 1e-11);
        EXPECT_NEAR(b, W - st.bump(x), 1e-11);
    }
    // Two plates: the surface velocity is the plate's, at the wall particle's own position too.
    const Walls plates(Box{0, 1, 0, 1, true}, bodies(std::make_unique<Plate>(0.0, true, -2.0),
                                                     std::make_unique<Plate>(1.0, false, 3.0)));
    EXPECT_EQ(plates.surfaceVelocity({0.3, -0.2}), (Vec2{-2.0, 0.0}));
    EXPECT_EQ(plates.surfaceVelocity({0.3, 1.2}), (Vec2{3.0, 0.0}));
}

TEST(Walls, SpinningCircleParticlesCarryTheSurfaceVelocity) {
    // Adami 2012's mirror is about the surface: a wall particle at depth d moves as the surface
    // (omega R), not as the material at its radius (omega (R - d)).
    const Walls w(Box{0, 4, 0, 4, false}, bodies(std::make_unique<Circle>(Vec2{2, 2}, 1.0, true, 5.0, 0.0)));
    const Vec2 v = w.surfaceVelocity({2.0, 2.0 + 0.7});
    EXPECT_NEAR(v.x, -5.0, 1e-14);
    EXPECT_NEAR(w.velocity({2.0, 2.7}).x, -3.5, 1e-14);
    EXPECT_NEAR(w.surfaceAcceleration({2.0, 2.7}).y, -25.0, 1e-13);
}

/// The laid particles of two concentric circles (Taylor-Couette) at spacing dx.
LaidParticles annulus(Real dx, WallLayout layout) {
    const Walls w(Box{0, 12, 0, 12, false}, bodies(std::make_unique<Circle>(Vec2{6, 6}, 2.0, true, 0.0, 0.0),
                                                   std::make_unique<Circle>(Vec2{6, 6}, 5.0, false, 0.0, 0.0)));
    return layParticles(w, Box{-3 * dx, 12 + 3 * dx, -3 * dx, 12 + 3 * dx, false}, dx, 3, 2, layout, 1.3 * dx, 100);
}

TEST(Layers, FittedCircleLayersSitAtHalfSpacingsFromTheSurface) {
    const Real dx = 0.2;
    const LaidParticles p = annulus(dx, WallLayout::Fitted);
    // Every wall particle is on a ring R -+ (k + 1/2) dx, k < 3 (to the projection's 1e-12).
    std::vector<int> perRing(6, 0);
    for (const Site& s : p.walls) {
        const Real r = norm(s.r - Vec2{6, 6});
        const Real inner = (2.0 - r) / dx - 0.5, outer = (r - 5.0) / dx - 0.5;
        const Real k = r < 3.5 ? inner : outer;
        ASSERT_NEAR(k, std::round(k), 1e-9) << "r = " << r;
        ASSERT_GE(std::round(k), 0);
        ASSERT_LT(std::round(k), 3);
        ++perRing[static_cast<std::size_t>(std::round(k) + (r < 3.5 ? 0 : 3))];
    }
    // Each ring holds round(2 pi r / dx) particles, about dx apart.
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(perRing[static_cast<std::size_t>(k)], std::lround(2 * kPi * (2.0 - (k + 0.5) * dx) / dx));
        EXPECT_EQ(perRing[static_cast<std::size_t>(k + 3)], std::lround(2 * kPi * (5.0 + (k + 0.5) * dx) / dx));
    }
    // The fluid's first layer is half a spacing from each wall.
    int first = 0;
    for (const Site& s : p.fluid) {
        const Real r = norm(s.r - Vec2{6, 6});
        EXPECT_GE(r - 2.0, 0.5 * dx - 1e-9);
        EXPECT_GE(5.0 - r, 0.5 * dx - 1e-9);
        first += std::fabs(r - 2.0 - 0.5 * dx) < 1e-9;
    }
    EXPECT_EQ(first, std::lround(2 * kPi * (2.0 + 0.5 * dx) / dx));
    // The particles tile the annulus: their areas sum to it within 0.5 %.
    Real area = 0;
    for (const Site& s : p.fluid) area += s.area;
    EXPECT_NEAR(area / (kPi * (25.0 - 4.0)), 1.0, 0.005);
}

TEST(Layers, NoGapAtCornersOrInConcaveParts) {
    // An L-shaped obstacle (a reflex corner and five convex ones), solid inside: every point of
    // the solid within the walls' depth, and of the fluid within its first layers, has a
    // particle within 0.9 dx. On a square lattice the farthest a point is from a site is
    // dx / sqrt(2) = 0.71 dx; a missing particle leaves a point a whole dx from the others.
    const Real dx = 0.1;
    const std::vector<Vec2> ell{{1, 1}, {3, 1}, {3, 2}, {2, 2}, {2, 3}, {1, 3}};
    const Walls w(Box{0, 4, 0, 4, false}, bodies(std::make_unique<Polygon>(ell, true, 0.0, 0.0)));
    for (WallLayout layout : {WallLayout::Fitted, WallLayout::Lattice}) {
        const LaidParticles p = layParticles(w, Box{-0.3, 4.3, -0.3, 4.3, false}, dx, 3, 2, layout, 0.13, 100);
        auto nearestTo = [&](Vec2 q) {
            Real best = std::numeric_limits<Real>::infinity();
            for (const auto* set : {&p.walls, &p.fluid})
                for (const Site& t : *set) best = std::min(best, norm(t.r - q));
            return best;
        };
        Real worst = 0;
        int probed = 0;
        for (Real x = 0.8; x <= 3.2; x += 0.013)
            for (Real y = 0.8; y <= 3.2; y += 0.013) {
                const Real d = w.signedDistance({x, y});
                if (d < -2.5 * dx || d > 1.5 * dx) continue;
                worst = std::max(worst, nearestTo({x, y}));
                ++probed;
            }
        EXPECT_GT(probed, 10000);
        EXPECT_LT(worst, 0.9 * dx) << wallLayoutName(layout);
    }
}

TEST(Layers, PlatesOnLatticeLinesAreLaidAsTheLattice) {
    // Fitted layers of plates at y = 0 and y = 1 with a lattice of 0.1: every particle on the
    // lattice (i + 1/2, j + 1/2) dx, as the [walls] plates of a channel.
    const Real dx = 0.1;
    const Walls w(Box{0, 1, 0, 1, true}, bodies(std::make_unique<Plate>(0.0, true, 0.0),
                                                std::make_unique<Plate>(1.0, false, 0.0)));
    const LaidParticles p = layParticles(w, Box{0, 1, -0.3, 1.3, true}, dx, 3, 2, WallLayout::Fitted, 0.13, 100);
    EXPECT_EQ(p.fluid.size(), 100u);
    EXPECT_EQ(p.walls.size(), 60u);
    for (const auto* set : {&p.fluid, &p.walls})
        for (const Site& s : *set) {
            EXPECT_NEAR(s.r.x / dx - 0.5, std::round(s.r.x / dx - 0.5), 1e-9);
            EXPECT_NEAR(s.r.y / dx - 0.5, std::round(s.r.y / dx - 0.5), 1e-9);
            EXPECT_NEAR(s.area, dx * dx, 1e-12);
        }
}

TEST(Layers, WithinReachMatchesBruteForce) {
    std::mt19937_64 gen(5);
    std::uniform_real_distribution<Real> u(0.0, 1.0);
    std::vector<Vec2> a(300), b(40);
    for (auto& p : a) p = {u(gen), u(gen)};
    for (auto& p : b) p = {u(gen), u(gen)};
    const Box box{0, 1, 0, 1, true};
    const auto hit = withinReach(a, b, 0.07, box);
    int count = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        bool brute = false;
        for (const Vec2& q : b) brute = brute || norm2(box.minimumImage(a[i] - q)) <= 0.07 * 0.07;
        EXPECT_EQ(static_cast<bool>(hit[i]), brute) << i;
        count += brute;
    }
    EXPECT_GT(count, 10) << "the test has points on both sides";
}

}  // namespace
}  // namespace rbcsph::geometry
