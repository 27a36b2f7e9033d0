// The half list (Newton's third law) and the pair loop over it, and the wall update over the
// StripList (Adami 2012, only the walls with fluid in reach) against its cell-list reference. The half list holds each pair
// of the full list exactly once, with j > i, and a particle of block b only meets blocks b and
// b + 1 (what makes the two-colour parallel loop race-free). The rates over it, the vector
// kernels of every SIMD target this machine can run (simd::availableTargets(): e.g. AVX3,
// AVX2, SSE4 and the portable fallback on an AVX-512 machine) and the scalar loop, equal the
// cell-list loop (each i gathering its own neighbours: the plain formula of
// sph/fluid_forces.hpp) in a disordered four-phase state with moving walls, repulsion between
// phases of different masses and particles across the periodic seam.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <random>
#include <set>
#include <utility>

#include "boundary/wall_adami2012.hpp"
#include "neighbor/cell_list.hpp"
#include "neighbor/strip_list.hpp"
#include "simd/target.hpp"
#include "sph/fluid_forces.hpp"
#include "sph/shifting_sun2017.hpp"

using namespace rbcsph;

namespace {
constexpr Real kDx = 0.2e-6;

/// A jittered lattice (spacing dx, jitter 0.3 dx) in a 10 dx-long periodic channel with 3 wall
/// rows per side; fluid phases in bands, random velocities, densities within 2 %.
struct Messy {
    Box box{0.0, 10 * kDx, -3 * kDx, 23 * kDx};
    ParticleSet ps;
    sph::FluidParams fp;
    Messy() {
        std::mt19937 gen(5);
        std::uniform_real_distribution<Real> jit(-0.3 * kDx, 0.3 * kDx), uv(-1e-3, 1e-3), ur(-0.02, 0.02);
        const std::array<Real, kPhaseCount> rho0{1025, 1100, 1098, 1025};
        const std::array<Real, kPhaseCount> mu{1e-3, 5e-3, 1e-3, 1e-3};
        std::int64_t id = 0;
        for (int r = 0; r < 26; ++r)
            for (int c = 0; c < 10; ++c) {
                const bool wall = r < 3 || r >= 23;
                const Phase ph = wall ? Phase::Wall : r < 9 ? Phase::Plasma : r < 12 ? Phase::Membrane : r < 18 ? Phase::Cytoplasm : Phase::Plasma;
                const auto k = static_cast<std::size_t>(ph);
                Vec2 pos{(c + 0.5) * kDx, (r - 2.5) * kDx};
                if (!wall) pos += Vec2{jit(gen), jit(gen)};
                pos.x = box.wrapX(pos.x);
                const Vec2 v = wall ? Vec2{r < 3 ? -2e-3 : 2e-3, 0} : Vec2{uv(gen), uv(gen)};
                ps.add({pos, v, rho0[k] * (1 + (wall ? 0.0 : ur(gen))), rho0[k] * kDx * kDx, rho0[k], mu[k], ph, -1,
                        id++});
            }
        fp.h = 1.5 * kDx;
        fp.eos = sph::Eos{sph::EosKind::Tait, 10.0, 5.0};
        const sph::RepulsionMonaghan1994 rm{100.0, 0.75 * kDx};
        fp.setRepulsionConservingMomentum(Phase::Plasma, Phase::Membrane, rm, 1025 * kDx * kDx, 1098 * kDx * kDx);
        fp.setRepulsionConservingMomentum(Phase::Cytoplasm, Phase::Membrane, rm, 1100 * kDx * kDx, 1098 * kDx * kDx);
        fp.setRepulsion(Phase::Plasma, Phase::Wall, {50.0, kDx});
    }
    /// Sort the particles for the list and build it (as Simulation does).
    void sortAndBuild(neighbor::StripList& l, Real rc, Real skin) {
        ps.permute(l.sortOrder(box, rc, skin, ps.x, ps.y));
        l.build(box, rc, skin, ps.x, ps.y);
    }
};

/// The messy state sorted and listed as Simulation does (support 2h, skin 5 % of it).
struct Listed {
    Messy m;
    sph::FluidForces ff{m.fp};
    Real rc = ff.kernel().support(), skin = 0.05 * rc;
    neighbor::StripList l;
    Listed() { m.sortAndBuild(l, rc, skin); }
};

Real maxAbs(const std::vector<Real>& v) {
    Real m = 0;
    for (Real a : v) m = std::max(m, std::fabs(a));
    return m;
}

/// Every particle's value of each field within 1e-12 of the field's largest |value|; the
/// first particle that is not, named. The loops compared add the same terms in different
/// orders: with ~24 terms per particle of either sign the round-off is a few 1e-16 of the
/// largest term, and a missing or doubled pair is >1e-3 of a value here.
void expectSameFields(const ParticleSet& ref, const ParticleSet& got,
                      std::initializer_list<std::vector<Real> ParticleSet::*> fields, const std::string& what) {
    for (auto f : fields) {
        const Real scale = maxAbs(ref.*f);
        ASSERT_GT(scale, 0.0) << what;
        for (std::size_t i = 0; i < ref.size(); ++i)
            ASSERT_NEAR((got.*f)[i], (ref.*f)[i], 1e-12 * scale) << what << ", particle " << i << " phase " << ref.phase[i];
    }
}
}  // namespace

TEST(HalfList, EachPairOnceWithTheLargerIndexAndOnlyInTheNextBlock) {
    Messy m;
    const Real rc = 2 * m.fp.h, skin = 0.05 * rc;
    neighbor::StripList l;
    m.sortAndBuild(l, rc, skin);
    std::set<std::pair<std::uint32_t, std::uint32_t>> full, half;
    for (std::uint32_t i = 0; i < m.ps.size(); ++i) {
        l.forEachNeighbor(i, m.ps.x.data(), m.ps.y.data(), [&](std::uint32_t j, Real, Real, Real) {
            if (j > i) full.insert({i, j});
        });
        l.forEachHalfNeighbor(i, m.ps.x.data(), m.ps.y.data(), [&](std::uint32_t j, Real, Real, Real) {
            EXPECT_GT(j, i);
            EXPECT_TRUE(half.insert({i, j}).second) << "pair listed twice: " << i << ", " << j;
        });
    }
    EXPECT_EQ(half, full);
    EXPECT_GT(half.size(), 2000u);  // ~12 pairs per particle: the test has pairs to check
    ASSERT_GE(l.blockCount(), 2u);
    for (std::size_t b = 0; b < l.blockCount(); ++b) {
        const std::uint32_t limit = l.blockBegin(std::min(b + 2, l.blockCount()));
        for (std::uint32_t i = l.blockBegin(b); i < l.blockBegin(b + 1); ++i)
            for (std::uint32_t k = 0; k < l.batchCount(i); ++k) {
                const auto bt = l.batches(i)[k];
                EXPECT_EQ(bt.loMask & bt.hiMask, 0) << "a lane in both runs";
                for (std::uint32_t lane = 0; lane < 8; ++lane) {
                    if (bt.mask() >> lane & 1u) { EXPECT_LT(bt.index(lane), limit); }
                }
            }
    }
}

TEST(HalfList, RatesEqualTheGatherOverTheCellList) {
    Listed s;
    auto& [m, ff, rc, skin, l] = s;
    // Move particles by up to 0.2 skin along each axis, some across the seam: the list stays
    // valid (rebuilds come at 0.5 skin).
    std::mt19937 gen(9);
    std::uniform_real_distribution<Real> d(-0.2 * skin, 0.2 * skin);
    for (std::size_t i = 0; i < m.ps.size(); ++i)
        if (m.ps.phase[i] != static_cast<std::int32_t>(Phase::Wall)) {
            m.ps.x[i] = m.box.wrapX(m.ps.x[i] + d(gen));
            m.ps.y[i] += d(gen);
        }
    ASSERT_FALSE(l.needsRebuild(m.ps.x, m.ps.y));
    neighbor::CellList cells;
    cells.build(m.box, rc, m.ps.x, m.ps.y);
    ff.computePressure(m.ps);
    boundary::updateWallsAdami2012(m.ps, cells, ff, {});

    ParticleSet ref = m.ps;
    ff.computeRates(ref, cells);
    const std::vector<simd::Target> targets = simd::availableTargets();
    ASSERT_GE(targets.size(), 2u) << "a vector target and the portable fallback at least";
    for (simd::Target t : targets)
        for (bool scalar : {false, true}) {
            ParticleSet got = m.ps;
            ff.setTarget(t);
            ff.useScalarPairLoop(scalar);
            ff.computeRates(got, l);
            expectSameFields(ref, got, {&ParticleSet::drho, &ParticleSet::ax, &ParticleSet::ay},
                             (scalar ? "scalar loop over the batches of " : "vector loop of ") + simd::targetName(t));
        }
}

TEST(HalfList, ShiftSumsOfThePairLoopEqualTheShiftingLoopOnEveryTarget) {
    // On the steps that shift, the vector pair loop makes particle shifting's sums on its own
    // pairs (kShift variants); ShiftingSun2017::computeSums, the plain loop over the same half
    // list, is the reference. Tolerance 1e-12 of the largest |sum|: as expectSameFields, the
    // same ~24 terms per particle added in another order (and V_j as m_j (1/rho_j), not
    // m_j/rho_j: an ulp per term).
    Listed s;
    auto& [m, ff, rc, skin, l] = s;
    neighbor::CellList cells;
    cells.build(m.box, rc, m.ps.x, m.ps.y);
    ff.computePressure(m.ps);
    boundary::updateWallsAdami2012(m.ps, cells, ff, {});
    sph::ShiftingParams sp;
    sp.spacing = kDx;
    sp.diffusivity = 1e-9;
    sp.maxShift = 0.1 * kDx;
    sph::ShiftingSun2017 ref(sp, ff.kernel());
    ref.computeSums(m.ps, l);
    const Real scale = std::max(maxAbs(ref.sx()), maxAbs(ref.sy()));
    ASSERT_GT(scale, 0.0);
    std::size_t compared = 0;
    for (simd::Target t : simd::availableTargets()) {
        ParticleSet got = m.ps;
        ff.setTarget(t);
        ff.useScalarPairLoop(false);
        ASSERT_TRUE(ff.makesShiftSums());
        sph::ShiftingSun2017 fused(sp, ff.kernel());
        fused.prepareSums(got.size());
        fused.clearSums(0, got.size());
        ff.setShiftSums({fused.sxData(), fused.syData(), fused.inverseWdx(), sp.antiClumping});
        ff.computeRates(got, l);
        ff.setShiftSums({});
        for (std::size_t i = 0; i < got.size(); ++i) {
            if (got.phase[i] == static_cast<std::int32_t>(Phase::Wall)) continue;  // walls' own sums are not made
            ASSERT_NEAR(fused.sx()[i], ref.sx()[i], 1e-12 * scale) << simd::targetName(t) << ", particle " << i;
            ASSERT_NEAR(fused.sy()[i], ref.sy()[i], 1e-12 * scale) << simd::targetName(t) << ", particle " << i;
            ++compared;
        }
        // The rates are those of the loop without the sums: bit for bit where the target's
        // multiply-adds are the hardware's (or there is none to fuse), to round-off where a build
        // whose baseline has FMA (-march=x86-64-v3) lets the compiler fuse the emulated ones of
        // SSE4 and the portable fallback differently in the two variants (measured there: the
        // last bits of some rates).
        ParticleSet plain = m.ps;
        ff.computeRates(plain, l);
        expectSameFields(plain, got, {&ParticleSet::drho, &ParticleSet::ax, &ParticleSet::ay},
                         std::string("the rates beside the shift's sums on ") + simd::targetName(t));
    }
    EXPECT_GT(compared, 0u);
}

TEST(HalfList, WallStateEqualsTheGatherOverTheCellList) {
    Listed s;
    auto& [m, ff, rc, skin, l] = s;
    neighbor::CellList cells;
    cells.build(m.box, rc, m.ps.x, m.ps.y);
    ff.computePressure(m.ps);
    // A body force on the plasma only, so that the per-phase term of the wall pressure counts.
    std::array<Vec2, kPhaseCount> g{};
    g[static_cast<std::size_t>(Phase::Plasma)] = {3e4, -1e4};
    ParticleSet ref = m.ps;
    boundary::updateWallsAdami2012(ref, cells, ff, g);
    std::size_t reached = 0, alone = 0;
    for (simd::Target t : simd::availableTargets())
        for (bool scalar : {false, true}) {
            ParticleSet got = m.ps;
            boundary::WallsAdami2012 walls(t);
            walls.useScalarLoop(scalar);
            walls.update(got, l, ff, g);
            expectSameFields(ref, got, {&ParticleSet::p, &ParticleSet::rho, &ParticleSet::wvx, &ParticleSet::wvy},
                             (scalar ? "scalar loop over the batches of " : "vector loop of ") + simd::targetName(t));
        }
    for (std::size_t i = 0; i < ref.size(); ++i)
        if (ref.phase[i] == static_cast<std::int32_t>(Phase::Wall)) (ref.wvx[i] == ref.vx[i] ? alone : reached)++;
    // Both kinds of wall state are in the test: with fluid within the support and without.
    EXPECT_GT(reached, 0u);
    EXPECT_GT(alone, 0u);
}
