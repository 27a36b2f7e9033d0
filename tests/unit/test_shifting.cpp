// Particle shifting (sph/shifting_sun2017.*, Sun et al. 2017): the pair formula, its loop over
// the StripList's half list against a brute-force gather of the same formula, and what it does
// to hand-checkable states: a uniform lattice (bulk, against wall rows, around a line of
// membrane particles) is a fixed point; a clumped pair is pushed apart, harder with the
// anti-clumping term; a hole pulls its neighbours in; a jittered lattice relaxes; the
// volume-weighted sum of the concentration gradients vanishes (pair antisymmetry: the shift
// has no net drift); membrane and wall particles are never moved; a capped shift is counted;
// the volume constraint removes a uniform density drift and nothing else.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/strip_list.hpp"
#include "sph/kernel.hpp"
#include "sph/shifting_sun2017.hpp"

using namespace rbcsph;

namespace {

constexpr Real kDx = 0.2e-6;
constexpr Real kH = 1.3 * kDx;
constexpr int kLayers = 3;

struct State {
    Box box;
    ParticleSet ps;
    neighbor::StripList list;
    sph::CubicSpline2D kernel{kH};

    /// nx x ny fluid sites between wall rows; rows [memLo, memHi) are membrane particles.
    State(int nx, int ny, int memLo = -1, int memHi = -1) {
        box = Box{0.0, nx * kDx, -kLayers * kDx, (ny + kLayers) * kDx};
        for (int j = -kLayers; j < ny + kLayers; ++j)
            for (int i = 0; i < nx; ++i) {
                const Phase ph = j < 0 || j >= ny ? Phase::Wall
                                 : j >= memLo && j < memHi ? Phase::Membrane
                                 : j < ny / 2             ? Phase::Plasma
                                                          : Phase::Cytoplasm;
                add({(i + 0.5) * kDx, (j + 0.5) * kDx}, ph);
            }
    }
    void add(Vec2 r, Phase ph) {
        const Real rho0 = ph == Phase::Cytoplasm ? 1050 : ph == Phase::Membrane ? 1098 : 1025;
        ParticleInit p;
        p.r = r;
        p.rho = rho0;
        p.rho0 = rho0;
        p.mass = rho0 * kDx * kDx;
        p.phase = ph;
        p.id = static_cast<std::int64_t>(ps.size());
        ps.add(p);
    }
    std::size_t site(int i, int j) const {
        for (std::size_t k = 0; k < ps.size(); ++k)
            if (std::fabs(ps.x[k] - (i + 0.5) * kDx) < 1e-3 * kDx && std::fabs(ps.y[k] - (j + 0.5) * kDx) < 1e-3 * kDx)
                return k;
        ADD_FAILURE() << "no site " << i << ", " << j;
        return 0;
    }
    /// Sort and list as Simulation does (support 2h, skin 5 % of it).
    void listUp() {
        const Real rc = kernel.support(), skin = 0.05 * rc;
        ps.permute(list.sortOrder(box, rc, skin, ps.x, ps.y));
        list.build(box, rc, skin, ps.x, ps.y);
    }
    sph::ShiftingParams params(Real dTau = 0.01 * kH * kH, Real R = 0.2) const {
        sph::ShiftingParams p;
        p.diffusivity = dTau;  // with tau = 1 s below: D tau = dTau
        p.interval = 1;
        p.antiClumping = R;
        p.spacing = kDx;
        p.maxShift = kDx;
        return p;
    }
};

/// The formula summed over every other particle (minimum image), no list: the reference.
Vec2 bruteSum(const State& s, std::size_t i, Real R) {
    const sph::CubicSpline2D& k = s.kernel;
    const Real invWdx = 1.0 / k.value(kDx);
    Vec2 sum{};
    for (std::size_t j = 0; j < s.ps.size(); ++j) {
        if (j == i) continue;
        if (s.ps.phaseOf(i) == Phase::Wall && s.ps.phaseOf(j) == Phase::Wall) continue;
        const Real dx = s.box.wrapDx(s.ps.x[i] - s.ps.x[j]), dy = s.ps.y[i] - s.ps.y[j];
        const Real r = std::hypot(dx, dy);
        if (!(r < k.support()) || r == 0) continue;
        const Real g = sph::shiftPairWeight(k.value(r), k.gradFactor(r), invWdx, R);
        const Real vj = s.ps.mass[j] / s.ps.rho[j];
        sum += Vec2{vj * g * dx, vj * g * dy};
    }
    return sum;
}

/// 1/h: the scale of a concentration-gradient sum (V_j |grad W| summed over the support).
constexpr Real kSumScale = 1.0 / kH;

}  // namespace

TEST(Shifting, ThePairWeightIsTheKernelGradientFactorTimesTheAntiClumpingTerm) {
    // g = [1 + R (W/W(dx))^4] F: at r = dx the bracket is 1 + R exactly; R = 0: F alone.
    const sph::CubicSpline2D k{kH};
    const Real invWdx = 1.0 / k.value(kDx);
    EXPECT_DOUBLE_EQ(sph::shiftPairWeight(k.value(kDx), k.gradFactor(kDx), invWdx, 0.2), 1.2 * k.gradFactor(kDx));
    EXPECT_DOUBLE_EQ(sph::shiftPairWeight(k.value(0.5 * kDx), k.gradFactor(0.5 * kDx), invWdx, 0.0),
                     k.gradFactor(0.5 * kDx));
    // Closer pairs are weighted more than in proportion to W: (W(dx/2)/W(dx))^4 > 1.
    const Real w = k.value(0.5 * kDx) * invWdx;
    EXPECT_DOUBLE_EQ(sph::shiftPairWeight(k.value(0.5 * kDx), k.gradFactor(0.5 * kDx), invWdx, 0.2),
                     (1 + 0.2 * w * w * w * w) * k.gradFactor(0.5 * kDx));
}

TEST(Shifting, ACapLimitsTheShiftToItsLengthAndSaysSo) {
    Real dx = 0, dy = 0;
    EXPECT_FALSE(sph::shiftFromSum(3.0, 4.0, 0.1, 1.0, dx, dy));  // |-0.1 (3, 4)| = 0.5 < 1
    EXPECT_DOUBLE_EQ(dx, -0.3);
    EXPECT_DOUBLE_EQ(dy, -0.4);
    EXPECT_TRUE(sph::shiftFromSum(3.0, 4.0, 1.0, 1.0, dx, dy));  // 5 capped to 1, same direction
    EXPECT_DOUBLE_EQ(dx, -0.6);
    EXPECT_DOUBLE_EQ(dy, -0.8);
}

TEST(Shifting, AUniformLatticeWithWallsAndAMembraneLineIsAFixedPoint) {
    // Bulk, the rows next to the walls (the walls count in the sums) and the rows around a
    // line of membrane particles (the membrane counts too): every sum cancels by symmetry.
    State s(20, 16, 7, 8);
    s.listUp();
    sph::ShiftingSun2017 sh(s.params(), s.kernel);
    const ParticleSet before = s.ps;
    sh.computeSums(s.ps, s.list);
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        if (s.ps.phaseOf(i) == Phase::Wall) continue;  // the outermost wall rows are one-sided
        // ~20 terms of size ~0.3/h each: round-off is ~1e-15 of the scale.
        ASSERT_LT(std::hypot(sh.sumX()[i], sh.sumY()[i]), 1e-12 * kSumScale) << "particle " << i;
    }
    const sph::ShiftResult r = sh.apply(s.ps, s.box, 1.0);
    EXPECT_EQ(r.capped, 0u);
    EXPECT_EQ(r.densityOffset, 0.0);  // rho = rho0: the volume is the reference volume
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        ASSERT_NEAR(s.ps.x[i], before.x[i], 1e-12 * kDx);
        ASSERT_NEAR(s.ps.y[i], before.y[i], 1e-12 * kDx);
        ASSERT_EQ(s.ps.rho[i], before.rho[i]);
    }
}

TEST(Shifting, TheHalfListLoopEqualsTheFormulaSummedOverEveryParticle) {
    // A jittered state across the periodic seam, with walls, membrane and both fluids, uneven
    // densities: every particle's sum against the brute-force reference.
    State s(14, 12, 5, 6);
    std::mt19937 gen(7);
    std::uniform_real_distribution<Real> jit(-0.3 * kDx, 0.3 * kDx), dr(-0.02, 0.02);
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        if (s.ps.phaseOf(i) == Phase::Wall) continue;
        s.ps.x[i] = s.box.wrapX(s.ps.x[i] + jit(gen));
        s.ps.y[i] += jit(gen);
        s.ps.rho[i] *= 1 + dr(gen);
    }
    s.listUp();
    sph::ShiftingSun2017 sh(s.params(), s.kernel);
    sh.computeSums(s.ps, s.list);
    Real scale = 0;
    for (std::size_t i = 0; i < s.ps.size(); ++i) scale = std::max(scale, std::hypot(sh.sumX()[i], sh.sumY()[i]));
    ASSERT_GT(scale, 0.01 * kSumScale);  // the jitter makes the sums of order 0.1-1 / h
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        if (s.ps.phaseOf(i) == Phase::Wall) continue;  // walls' own sums are not used
        const Vec2 ref = bruteSum(s, i, 0.2);
        // The same ~20 terms in another order: round-off ~1e-15 of the largest sum.
        ASSERT_NEAR(sh.sumX()[i], ref.x, 1e-12 * scale) << "particle " << i;
        ASSERT_NEAR(sh.sumY()[i], ref.y, 1e-12 * scale) << "particle " << i;
    }
}

TEST(Shifting, TheVolumeWeightedSumsCancelSoTheShiftHasNoNetDrift) {
    // sum_i V_i s_i = sum over pairs V_i V_j g (r_ij - r_ij) = 0: each pair's two shares are equal
    // and opposite. Over all particles (walls' sums included), to round-off.
    State s(14, 12, 5, 6);
    std::mt19937 gen(11);
    std::uniform_real_distribution<Real> jit(-0.3 * kDx, 0.3 * kDx);
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        if (s.ps.phaseOf(i) == Phase::Wall) continue;
        s.ps.x[i] = s.box.wrapX(s.ps.x[i] + jit(gen));
        s.ps.y[i] += jit(gen);
    }
    s.listUp();
    sph::ShiftingSun2017 sh(s.params(), s.kernel);
    sh.computeSums(s.ps, s.list);
    Real nx = 0, ny = 0, norm = 0;
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        const Real v = s.ps.mass[i] / s.ps.rho[i];
        nx += v * sh.sumX()[i];
        ny += v * sh.sumY()[i];
        norm += v * std::hypot(sh.sumX()[i], sh.sumY()[i]);
    }
    EXPECT_LT(std::fabs(nx), 1e-13 * norm);
    EXPECT_LT(std::fabs(ny), 1e-13 * norm);
}

TEST(Shifting, AClumpedPairIsPushedApartHarderWithTheAntiClumpingTerm) {
    auto separationAfter = [](Real R) {
        State s(20, 16);
        const std::size_t a = s.site(10, 4);
        s.ps.x[a] += 0.7 * kDx;  // 0.3 dx from (11, 4)
        const std::int64_t ida = s.ps.id[a], idb = s.ps.id[s.site(11, 4)];
        s.listUp();
        sph::ShiftingSun2017 sh(s.params(0.01 * kH * kH, R), s.kernel);
        sh.shift(s.ps, s.list, 1.0);
        Vec2 ra{}, rb{};
        for (std::size_t i = 0; i < s.ps.size(); ++i) {
            if (s.ps.id[i] == ida) ra = s.ps.pos(i);
            if (s.ps.id[i] == idb) rb = s.ps.pos(i);
        }
        return std::hypot(ra.x - rb.x, ra.y - rb.y) / kDx;
    };
    const Real plain = separationAfter(0.0), sun = separationAfter(0.2);
    EXPECT_GT(plain, 0.3);  // apart, not together
    EXPECT_GT(sun - 0.3, 1.5 * (plain - 0.3)) << "plain " << plain << ", R = 0.2: " << sun;
}

TEST(Shifting, AHolePullsItsNeighboursIn) {
    State s(20, 16);
    const Vec2 hole = s.ps.pos(s.site(10, 5));
    // The state without that site.
    ParticleSet kept;
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        if (std::hypot(s.ps.x[i] - hole.x, s.ps.y[i] - hole.y) < 1e-3 * kDx) continue;
        ParticleInit p{s.ps.pos(i), {}, s.ps.rho[i], s.ps.mass[i], s.ps.rho0[i], 0, s.ps.phaseOf(i), -1,
                       static_cast<std::int64_t>(kept.size())};
        kept.add(p);
    }
    s.ps = std::move(kept);
    s.listUp();
    const ParticleSet before = s.ps;
    sph::ShiftingSun2017 sh(s.params(), s.kernel);
    sh.shift(s.ps, s.list, 1.0);
    int checked = 0;
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        const Real ox = before.x[i] - hole.x, oy = before.y[i] - hole.y;
        if (std::hypot(ox, oy) > 1.01 * kDx) continue;  // the four neighbours at dx
        const Real mx = s.ps.x[i] - before.x[i], my = s.ps.y[i] - before.y[i];
        EXPECT_LT(mx * ox + my * oy, 0.0) << "neighbour " << i << " moved away from the hole";
        EXPECT_LT(std::fabs(mx * oy - my * ox), 1e-9 * std::hypot(mx, my) * kDx) << "not straight towards it";
        ++checked;
    }
    EXPECT_EQ(checked, 4);
}

TEST(Shifting, AJitteredLatticeRelaxes) {
    // Uniform jitter of +-0.3 dx on a lattice between walls; repeated shifts at D tau = 0.01 h^2
    // (explicit diffusion, well inside its stability bound ~h^2/4): the smallest separation
    // grows and the concentration gradients fall.
    State s(16, 14);
    std::mt19937 gen(3);
    std::uniform_real_distribution<Real> jit(-0.3 * kDx, 0.3 * kDx);
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        if (s.ps.phaseOf(i) == Phase::Wall) continue;
        s.ps.x[i] = s.box.wrapX(s.ps.x[i] + jit(gen));
        s.ps.y[i] += jit(gen);
    }
    auto minSeparation = [&] {
        Real m = 1e9;
        for (std::size_t i = 0; i < s.ps.size(); ++i)
            for (std::size_t j = i + 1; j < s.ps.size(); ++j)
                if (s.ps.phaseOf(i) != Phase::Wall || s.ps.phaseOf(j) != Phase::Wall)
                    m = std::min(m, std::hypot(s.box.wrapDx(s.ps.x[i] - s.ps.x[j]), s.ps.y[i] - s.ps.y[j]));
        return m / kDx;
    };
    auto rmsSum = [&](const sph::ShiftingSun2017& sh) {
        Real s2 = 0;
        std::size_t n = 0;
        for (std::size_t i = 0; i < s.ps.size(); ++i)
            if (s.ps.phaseOf(i) != Phase::Wall) { s2 += sh.sumX()[i] * sh.sumX()[i] + sh.sumY()[i] * sh.sumY()[i]; ++n; }
        return std::sqrt(s2 / static_cast<Real>(n));
    };
    sph::ShiftingSun2017 sh(s.params(), s.kernel);
    const Real min0 = minSeparation();
    s.listUp();
    sh.computeSums(s.ps, s.list);
    const Real rms0 = rmsSum(sh);
    for (int k = 0; k < 200; ++k) {
        s.listUp();  // rebuilt every time: the test does not depend on the skin
        sh.shift(s.ps, s.list, 1.0);
    }
    s.listUp();
    sh.computeSums(s.ps, s.list);
    const Real min1 = minSeparation(), rms1 = rmsSum(sh);
    EXPECT_GT(min1, min0 + 0.2) << "from " << min0 << " to " << min1 << " dx";
    EXPECT_LT(rms1, 0.3 * rms0) << "from " << rms0 * kH << " to " << rms1 * kH << " (x h)";
}

TEST(Shifting, MembraneAndWallParticlesAreNeverMovedAndCappedShiftsAreCounted) {
    State s(14, 12, 5, 6);
    std::mt19937 gen(5);
    std::uniform_real_distribution<Real> jit(-0.3 * kDx, 0.3 * kDx);
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        if (s.ps.phaseOf(i) == Phase::Wall) continue;
        s.ps.x[i] = s.box.wrapX(s.ps.x[i] + jit(gen));
        s.ps.y[i] += jit(gen);
    }
    s.listUp();
    const ParticleSet before = s.ps;
    // A huge D tau with a cap of 0.01 dx: every fluid shift is capped, so each one moved is
    // moved by exactly the cap.
    auto p = s.params(10 * kH * kH);
    p.maxShift = 0.01 * kDx;
    sph::ShiftingSun2017 sh(p, s.kernel);
    const std::size_t capped = sh.shift(s.ps, s.list, 1.0).capped;
    std::size_t fluid = 0;
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        const Real moved = std::hypot(s.box.wrapDx(s.ps.x[i] - before.x[i]), s.ps.y[i] - before.y[i]);
        const Phase ph = s.ps.phaseOf(i);
        if (ph == Phase::Wall || ph == Phase::Membrane) {
            EXPECT_EQ(moved, 0.0) << phaseName(ph) << " particle " << i << " moved";
        } else {
            ++fluid;
            EXPECT_NEAR(moved, 0.01 * kDx, 1e-9 * kDx);
        }
    }
    EXPECT_EQ(capped, fluid);
}

TEST(Shifting, ItIsDueEveryIntervalSteps) {
    const State s(4, 4);
    auto p = s.params();
    p.interval = 10;
    const sph::ShiftingSun2017 sh(p, s.kernel);
    EXPECT_FALSE(sh.due(5));
    EXPECT_TRUE(sh.due(10));
    EXPECT_TRUE(sh.due(20));
    EXPECT_FALSE(sh.due(21));
}

TEST(Shifting, TheVolumeConstraintRemovesAUniformDriftAndKeepsTheDifferences) {
    // Every non-wall density 0.5 % above its rho0, plus a known pattern: after one offset the
    // total volume sum m/rho equals sum m/rho0 to second order in the drift (one Newton step:
    // (5e-3)^2 relative), every non-wall density moved by the same amount, the walls not at all.
    State s(14, 12, 5, 6);
    std::mt19937 gen(13);
    std::uniform_real_distribution<Real> pattern(-0.002, 0.002);
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        if (s.ps.phaseOf(i) == Phase::Wall) continue;
        s.ps.rho[i] = s.ps.rho0[i] * (1.005 + pattern(gen));
    }
    const ParticleSet before = s.ps;
    const Real offset = sph::volumeDensityOffset(s.ps);
    Real v0 = 0, ref = 0;
    for (std::size_t i = 0; i < s.ps.size(); ++i)
        if (s.ps.phaseOf(i) != Phase::Wall) { v0 += s.ps.mass[i] / s.ps.rho[i]; ref += s.ps.mass[i] / s.ps.rho0[i]; }
    ASSERT_LT(v0, ref);  // compressed: the offset lowers the densities
    EXPECT_LT(offset, 0.0);
    s.listUp();
    sph::ShiftingSun2017 sh(s.params(0.0), s.kernel);  // D = 0: the constraint alone
    const sph::ShiftResult r = sh.shift(s.ps, s.list, 1.0);
    EXPECT_EQ(r.densityOffset, offset);
    Real v1 = 0;
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        const std::size_t k = static_cast<std::size_t>(s.ps.id[i]);  // listUp reordered: compare by id
        Real was = 0;
        for (std::size_t j = 0; j < before.size(); ++j)
            if (static_cast<std::size_t>(before.id[j]) == k) was = before.rho[j];
        if (s.ps.phaseOf(i) == Phase::Wall) {
            EXPECT_EQ(s.ps.rho[i], was);
            continue;
        }
        EXPECT_NEAR(s.ps.rho[i] - was, offset, 1e-12 * s.ps.rho0[i]);
        v1 += s.ps.mass[i] / s.ps.rho[i];
    }
    EXPECT_NEAR(v1 / ref, 1.0, 3 * 0.005 * 0.005);
    EXPECT_LT(std::fabs(v1 / ref - 1), 0.1 * std::fabs(v0 / ref - 1));
}
