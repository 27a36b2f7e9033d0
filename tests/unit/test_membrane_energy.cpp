// Energies and forces of the spring ring (paper eqs. 1-5): F = -grad E for each term, zero net
// force and torque, invariances, and the regular polygon worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "membrane/membrane_params.hpp"
#include "membrane/ring_energy.hpp"
#include "membrane/ring_shape.hpp"

using namespace rbcsph;
using namespace rbcsph::membrane;

namespace {

constexpr Real kPi = std::numbers::pi;

/// A strongly deformed ring: the paper's circle with random radial modulation of +-30 % and
/// tangential jitter of +-40 % of the spacing, so every spring, angle and the area are far from
/// their rest values (and some angles are concave).
std::vector<Vec2> deformedRing(int n, std::uint64_t seed) {
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<Real> u(-1, 1);
    constexpr Real kRadial = 0.3;
    constexpr Real kTangential = 0.4;
    std::vector<Vec2> ring(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const Real phi = 2 * kPi * (i + kTangential * u(gen)) / n;
        const Real r = kPaperRadius * (1 + kRadial * u(gen));
        ring[static_cast<std::size_t>(i)] = {r * std::cos(phi), r * std::sin(phi)};
    }
    return ring;
}

Real termEnergy(const std::vector<Vec2>& ring, const MembraneParams& p, Term t) {
    const Energies e = computeEnergies(ring, p);
    switch (t) {
        case Term::Stretch: return e.stretch;
        case Term::Bend: return e.bend;
        case Term::Area: return e.area;
    }
    return 0;
}

}  // namespace

class ForceGradient : public ::testing::TestWithParam<Term> {};

TEST_P(ForceGradient, ForceIsMinusCentralDifferenceGradient) {
    const Term term = GetParam();
    for (int n : {3, 5, 88}) {
        for (std::uint64_t seed : {1u, 2u, 3u}) {
            const MembraneParams p = MembraneParams::section21(n);
            std::vector<Vec2> ring = deformedRing(n, seed);
            std::vector<Vec2> f(ring.size());
            addTermForces(ring, p, term, f);
            // Step 1e-5 l0: truncation error ~ (h/l0)^2 = 1e-10, round-off ~ eps l0/h = 1e-11,
            // both well below the 1e-6 required by the issue.
            const Real h = 1e-5 * p.l0;
            Real worst = 0;
            const Real scale = maxForce(f);
            ASSERT_GT(scale, 0.0);
            for (std::size_t i = 0; i < ring.size(); ++i) {
                for (int c = 0; c < 2; ++c) {
                    auto shifted = [&](Real d) {
                        std::vector<Vec2> r = ring;
                        (c == 0 ? r[i].x : r[i].y) += d;
                        return termEnergy(r, p, term);
                    };
                    const Real fd = -(shifted(h) - shifted(-h)) / (2 * h);
                    const Real an = c == 0 ? f[i].x : f[i].y;
                    worst = std::max(worst, std::abs(fd - an));
                }
            }
            // Relative to the largest force on the ring (issue 3: relative error < 1e-6).
            EXPECT_LT(worst / scale, 1e-6) << "n = " << n << ", seed = " << seed;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(EachTerm, ForceGradient,
                         ::testing::Values(Term::Stretch, Term::Bend, Term::Area));

TEST(RingForces, TotalEqualsSumOfTermsAndEnergiesAgree) {
    const MembraneParams p = MembraneParams::table1();
    const auto ring = deformedRing(88, 11);
    std::vector<Vec2> all(ring.size()), parts(ring.size());
    const Energies e = addForces(ring, p, all);
    Real sum = 0;
    for (Term t : {Term::Stretch, Term::Bend, Term::Area}) sum += addTermForces(ring, p, t, parts);
    const Energies e2 = computeEnergies(ring, p);
    // Same operations in a different order: agreement to a few ulps (1e-14 relative).
    EXPECT_NEAR(e.total(), sum, 1e-14 * e.total());
    EXPECT_NEAR(e.total(), e2.total(), 1e-14 * e.total());
    const Real scale = maxForce(all);
    for (std::size_t i = 0; i < ring.size(); ++i) EXPECT_LT(norm(all[i] - parts[i]), 1e-12 * scale);
}

TEST(RingForces, AddsToExistingForces) {
    const MembraneParams p = MembraneParams::section21();
    const auto ring = deformedRing(88, 4);
    std::vector<Vec2> f(ring.size()), g(ring.size(), Vec2{1.0, -2.0});
    addForces(ring, p, f);
    addForces(ring, p, g);
    for (std::size_t i = 0; i < ring.size(); ++i) {
        EXPECT_DOUBLE_EQ(g[i].x, f[i].x + 1.0);
        EXPECT_DOUBLE_EQ(g[i].y, f[i].y - 2.0);
    }
}

TEST(RingForces, NetForceAndTorqueVanish) {
    for (const MembraneParams& p : {MembraneParams::section21(), MembraneParams::table1()}) {
        for (std::uint64_t seed : {5u, 6u}) {
            auto ring = deformedRing(88, seed);
            for (Vec2& r : ring) r += Vec2{3e-6, -7e-6};  // off the origin: torque is not trivial
            std::vector<Vec2> f(ring.size());
            addForces(ring, p, f);
            Vec2 net;
            Real torque = 0, sumF = 0, sumRF = 0;
            for (std::size_t i = 0; i < ring.size(); ++i) {
                net += f[i];
                torque += cross(ring[i], f[i]);
                sumF += norm(f[i]);
                sumRF += norm(ring[i]) * norm(f[i]);
            }
            // Every term is a function of differences and is rotation invariant, so the sums
            // cancel up to round-off: 1e-13 of the sum of magnitudes (88 terms, eps 2.2e-16).
            EXPECT_LT(norm(net), 1e-13 * sumF);
            EXPECT_LT(std::abs(torque), 1e-13 * sumRF);
        }
    }
}

TEST(RingEnergies, InvariantUnderTranslationRotationAndRenumbering) {
    const MembraneParams p = MembraneParams::section21();
    const auto ring = deformedRing(88, 9);
    const Energies ref = computeEnergies(ring, p);
    const Real angle = 0.7;
    const Real c = std::cos(angle), s = std::sin(angle);
    const Vec2 shift{4e-6, -2.5e-6};
    std::vector<Vec2> moved(ring.size()), rotated(ring.size()), renumbered(ring.size());
    const std::size_t k = 17;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        moved[i] = ring[i] + shift;
        rotated[i] = {c * ring[i].x - s * ring[i].y, s * ring[i].x + c * ring[i].y};
        renumbered[i] = ring[(i + k) % ring.size()];
    }
    // Round-off only (coordinates change in their last bits): 1e-10 relative. Translation by
    // 4 um on 3 um positions loses ~1 digit in the differences; E_s is tiny here, so the
    // tolerance is taken on each term against the total.
    for (const auto* r : {&moved, &rotated, &renumbered}) {
        const Energies e = computeEnergies(*r, p);
        EXPECT_NEAR(e.stretch, ref.stretch, 1e-10 * ref.total());
        EXPECT_NEAR(e.bend, ref.bend, 1e-10 * ref.total());
        EXPECT_NEAR(e.area, ref.area, 1e-10 * ref.total());
    }
    // Reversing the order flips the sign of the area: E_s changes, E_l and E_b do not.
    std::vector<Vec2> reversed(ring.rbegin(), ring.rend());
    const Energies er = computeEnergies(reversed, p);
    EXPECT_NEAR(er.stretch, ref.stretch, 1e-12 * ref.total());
    EXPECT_NEAR(er.bend, ref.bend, 1e-12 * ref.total());
    EXPECT_NEAR(signedArea(reversed), -signedArea(ring), 1e-12 * signedArea(ring));
}

// Regular N-gon of circumradius R, worked out by hand:
//   spring length     l = 2 R sin(pi/N)
//   turning angle     theta = 2 pi / N at every particle, so tan^2(theta/2) = tan^2(pi/N)
//   area              s = N/2 R^2 sin(2 pi/N)  (N isosceles triangles of apex 2 pi/N)
//   E_l = 1/2 Kl N ((l - l0)/l0)^2,  E_b = 1/2 Kb N tan^2(pi/N),  E_s = 1/2 Ks ((s - se)/se)^2.
// By symmetry each force is radial, F_i = f r_i/R. A uniform dilation R -> R + dR moves every
// particle by dR r_i/R, so dE = -sum_i F_i . dr_i = -N f dR, i.e. f = -(1/N) dE/dR:
//   stretch: dE_l/dR = Kl N (l - l0)/l0^2 * 2 sin(pi/N)       -> f_l = -2 Kl (l - l0) sin(pi/N)/l0^2
//   bend:    E_b does not depend on R                         -> f_b = 0
//   area:    dE_s/dR = Ks (s - se)/se^2 * N R sin(2 pi/N)      -> f_s = -Ks (s - se) R sin(2pi/N)/se^2
TEST(RingEnergies, RegularPolygonByHand) {
    for (int n : {3, 4, 12, 88}) {
        MembraneParams p;
        p.kl = 2e-12;
        p.kb = 5e-12;
        p.ks = 7e-8;
        p.l0 = 0.9 * chordLength(n, kPaperRadius);  // stretched springs
        p.se = 0.55 * kPi * kPaperRadius * kPaperRadius;
        const Real R = 1.1 * kPaperRadius;
        const auto ring = makeCircle(n, R, Vec2{1e-6, 2e-6});
        const Real sn = std::sin(kPi / n);
        const Real l = 2 * R * sn;
        const Real s = 0.5 * n * R * R * std::sin(2 * kPi / n);
        const Real tn = std::tan(kPi / n);
        const Real strain = (l - p.l0) / p.l0;
        const Real el = 0.5 * p.kl * n * strain * strain;
        const Real eb = 0.5 * p.kb * n * tn * tn;
        const Real es = 0.5 * p.ks * ((s - p.se) / p.se) * ((s - p.se) / p.se);
        std::vector<Vec2> f(ring.size());
        const Energies e = addForces(ring, p, f);
        // Closed forms vs the loop: round-off only, 1e-12 relative.
        EXPECT_NEAR(e.stretch, el, 1e-12 * el) << n;
        EXPECT_NEAR(e.bend, eb, 1e-12 * eb) << n;
        EXPECT_NEAR(e.area, es, 1e-12 * es) << n;
        EXPECT_NEAR(signedArea(ring), s, 1e-12 * s);
        const Real fr = -2 * p.kl * (l - p.l0) * sn / (p.l0 * p.l0) -
                        p.ks * (s - p.se) * R * std::sin(2 * kPi / n) / (p.se * p.se);
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const Vec2 radial = (ring[i] - Vec2{1e-6, 2e-6}) / R;
            const Vec2 expected = fr * radial;
            EXPECT_LT(norm(f[i] - expected), 1e-10 * std::abs(fr)) << n << " particle " << i;
        }
        // Bending alone gives no force on a regular polygon (scale invariance, see above).
        std::vector<Vec2> fb(ring.size());
        addTermForces(ring, p, Term::Bend, fb);
        EXPECT_LT(maxForce(fb), 1e-10 * p.kb / p.l0);
    }
    // The equilateral triangle: every turning angle is 120 deg, tan^2(60 deg) = 3, E_b = 9/2 Kb.
    MembraneParams p = MembraneParams::section21(3);
    EXPECT_NEAR(computeEnergies(makeCircle(3, kPaperRadius), p).bend, 4.5 * p.kb, 1e-12 * p.kb);
}

TEST(RingEnergies, PaperCircleHasNoStretch) {
    const MembraneParams p = MembraneParams::section21();
    const auto ring = makeCircle(kPaperParticles, kPaperRadius);
    const Energies e = computeEnergies(ring, p);
    // l0 is the chord of the initial circle: no stretching energy (round-off 1e-30 J/m).
    EXPECT_LT(e.stretch, 1e-30);
    // E_s of the inscribed 88-gon, s = N/2 R0^2 sin(2 pi/N) (0.08 % below pi R0^2), against
    // se = 0.55 pi R0^2.
    const Real s = 0.5 * kPaperParticles * kPaperRadius * kPaperRadius *
                   std::sin(2 * kPi / kPaperParticles);
    const Real d = (s - p.se) / p.se;
    EXPECT_NEAR(e.area, 0.5 * p.ks * d * d, 1e-12 * e.area);
    EXPECT_EQ(e.clampedAngles, 0);
}

TEST(BendAngle, HairpinIsClampedAndCounted) {
    // next folds back onto prev: theta = pi, 1 + cos = 0.
    const BendTerm t = bendAngle({0, 0}, {1e-7, 0}, {0, 0}, 3e-12);
    EXPECT_TRUE(t.clamped);
    EXPECT_TRUE(std::isfinite(t.energy));
    EXPECT_TRUE(std::isfinite(t.forcePrev.x) && std::isfinite(t.forceNext.y));
    std::vector<Vec2> ring{{0, 0}, {1e-7, 0}, {0, 0}, {0.5e-7, 1e-7}};
    ring[2] = {1e-15, 0};  // almost on particle 0: folded ring
    const Energies e = computeEnergies(ring, MembraneParams::section21(4));
    EXPECT_GE(e.clampedAngles, 1);
    // A straight line: zero energy, zero force.
    const BendTerm s = bendAngle({0, 0}, {1e-7, 0}, {2e-7, 0}, 3e-12);
    EXPECT_FALSE(s.clamped);
    EXPECT_EQ(s.energy, 0.0);
    EXPECT_EQ(norm(s.forcePrev), 0.0);
}
