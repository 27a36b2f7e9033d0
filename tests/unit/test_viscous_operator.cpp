// The implicit viscous step's pieces (issue 14; docs/equations.md 4.3 and 7.1): the interface
// viscosity, the operator S of sph/viscous_operator.hpp (symmetric, positive definite, its
// diagonal, and the same Laplacian as the explicit pair loop: S v - b = m v - dt m a_visc with
// a_visc what FluidForces adds), the solve (momentum conserved, warm start), and the pair loop's
// switch that leaves the viscous term to the implicit step. A disordered channel state with
// walls moving at +-2 mm/s, three materials of viscosity 1, 5 and 1 mPa s (a contrast across two
// interfaces) and particles across the periodic seam.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "boundary/wall_adami2012.hpp"
#include "neighbor/strip_list.hpp"
#include "simd/target.hpp"
#include "solver/reduction.hpp"
#include "sph/fluid_forces.hpp"
#include "sph/viscosity_morris1997.hpp"
#include "sph/viscous_operator.hpp"

using namespace rbcsph;

namespace {
constexpr Real kDx = 0.2e-6;
constexpr Real kDt = 1e-7;  // ~12 times the explicit viscous limit of the 5 mPa s layer

/// A jittered lattice (jitter 0.3 dx) in a 10 dx periodic channel, 3 wall rows per side, bands of
/// plasma (1 mPa s), a 5 mPa s fluid and a third material, random velocities, densities within 2 %.
struct State {
    Box box;
    ParticleSet ps;
    sph::FluidParams fp;
    neighbor::StripList list;
    /// `columns` lattice columns along x (10: 260 particles).
    explicit State(int columns = 10) : box{0.0, columns * kDx, -3 * kDx, 23 * kDx} {
        std::mt19937 gen(11);
        std::uniform_real_distribution<Real> jit(-0.3 * kDx, 0.3 * kDx), uv(-1e-3, 1e-3), ur(-0.02, 0.02);
        std::int64_t id = 0;
        for (int r = 0; r < 26; ++r)
            for (int c = 0; c < columns; ++c) {
                const bool wall = r < 3 || r >= 23;
                const Phase ph = wall ? Phase::Wall : r < 9 ? Phase::Plasma : r < 12 ? Phase::Membrane
                                                          : r < 18 ? Phase::Cytoplasm : Phase::Plasma;
                const Real rho0 = ph == Phase::Cytoplasm ? 1100 : ph == Phase::Membrane ? 1098 : 1025;
                const Real mu = ph == Phase::Cytoplasm ? 5e-3 : 1e-3;
                Vec2 pos{(c + 0.5) * kDx, (r - 2.5) * kDx};
                if (!wall) pos += Vec2{jit(gen), jit(gen)};
                pos.x = box.wrapX(pos.x);
                const Vec2 v = wall ? Vec2{r < 3 ? -2e-3 : 2e-3, 0} : Vec2{uv(gen), uv(gen)};
                ps.add({pos, v, rho0 * (1 + (wall ? 0.0 : ur(gen))), rho0 * kDx * kDx, rho0, mu, ph, -1, id++});
            }
        fp.h = 1.3 * kDx;
        fp.eos = sph::Eos{sph::EosKind::Linear, 1.0, 0.0};
        const Real rc = 2 * fp.h;
        ps.permute(list.sortOrder(box, rc, 0.05 * rc, ps.x, ps.y));
        list.build(box, rc, 0.05 * rc, ps.x, ps.y);
    }
    Real eta2() const { return fp.etaFactor * fp.h * fp.h; }
    bool wall(std::size_t i) const { return ps.phaseOf(i) == Phase::Wall; }
};

Real dot(const std::vector<Real>& a, const std::vector<Real>& b) {
    Real s = 0;
    for (std::size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
    return s;
}

/// Random vectors of the operator's size ((x, y) of particle i at 2i, 2i + 1) with zeros on the
/// walls' rows (what the solver sees: the walls are identity rows with b = 0).
std::vector<Real> randomFluidVector(const State& s, unsigned seed) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<Real> u(-1.0, 1.0);
    const std::size_t n = s.ps.size();
    std::vector<Real> v(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        v[2 * i] = s.wall(i) ? 0.0 : u(gen);
        v[2 * i + 1] = s.wall(i) ? 0.0 : u(gen);
    }
    return v;
}
}  // namespace

TEST(InterfaceViscosity, IsTwiceTheHarmonicMeanAndExactlyMorrisForEqualViscosities) {
    // mu_ij = 4 mu_i mu_j / (mu_i + mu_j): 2 mu for equal viscosities, bit for bit (the factor
    // s_ij is exactly 1, so a fluid of one viscosity is unchanged by issue 14), symmetric, and
    // closer to the smaller viscosity: 1 and 5 mPa s give 3.33 mPa s, not Morris' 6.
    for (Real mu : {1e-3, 1.2e-3, 6e-3, 0.1, 3.7}) {
        EXPECT_EQ(sph::interfaceViscosityFactor(mu, mu), 1.0) << mu;
        EXPECT_EQ(sph::interfaceViscosity(mu, mu), mu + mu) << mu;
    }
    EXPECT_NEAR(sph::interfaceViscosity(1e-3, 5e-3), 4 * 1e-3 * 5e-3 / 6e-3, 1e-18);
    EXPECT_EQ(sph::interfaceViscosity(1e-3, 5e-3), sph::interfaceViscosity(5e-3, 1e-3));
    EXPECT_EQ(sph::interfaceViscosityFactor(0.0, 0.0), 1.0);  // no viscosity: no NaN
}

TEST(ViscousOperator, IsSymmetricAndPositiveDefinite) {
    // x . S y = y . S x to round-off (m_i m_j k_ij is symmetric; the walls' rows are identity
    // rows that the fluid rows do not reach), and x . S x > x . M x > 0 (S = M + a diffusion).
    State s;
    sph::ViscousOperator op;
    op.assemble(s.ps, s.list, sph::CubicSpline2D(s.fp.h), s.eta2(), kDt);
    ASSERT_GT(op.pairCount(), 1500u);  // ~7 fluid pairs per particle: the test has pairs to check
    const std::size_t n = s.ps.size();
    for (unsigned seed = 1; seed <= 3; ++seed) {
        const auto x = randomFluidVector(s, seed), y = randomFluidVector(s, seed + 10);
        std::vector<Real> sx(2 * n), sy(2 * n);
        op.apply(x, sx);
        op.apply(y, sy);
        const Real a = dot(x, sy), b = dot(y, sx);
        EXPECT_NEAR(a, b, 1e-12 * (std::fabs(a) + std::fabs(b))) << "seed " << seed;
        Real mass = 0;
        for (std::size_t i = 0; i < n; ++i) mass += s.ps.mass[i] * (x[2 * i] * x[2 * i] + x[2 * i + 1] * x[2 * i + 1]);
        EXPECT_GT(dot(x, sx), mass) << "seed " << seed;
    }
}

TEST(ViscousOperator, DiagonalIsTheDiagonalOfTheProduct) {
    // (S e_i)_i = diag_i for unit vectors of fluid and wall rows (both components).
    State s;
    sph::ViscousOperator op;
    op.assemble(s.ps, s.list, sph::CubicSpline2D(s.fp.h), s.eta2(), kDt);
    const std::size_t n = s.ps.size();
    std::vector<Real> d(2 * n), e(2 * n, 0.0), se(2 * n);
    op.diagonal(d);
    for (std::size_t i = 0; i < 2 * n; i += 37) {
        e.assign(2 * n, 0.0);
        e[i] = 1.0;
        op.apply(e, se);
        EXPECT_NEAR(se[i], d[i], 1e-13 * d[i]) << "row " << i;
        if (s.wall(i / 2)) {
            EXPECT_EQ(d[i], 1.0) << "a wall row is an identity row";
        } else {
            EXPECT_GT(d[i], s.ps.mass[i / 2]);
        }
    }
}

TEST(ViscousOperator, EveryTargetGivesTheSameOperatorToRoundOff) {
    // The slot kernel (the pair weights over the half list's batches, in each target's batch
    // layout) and the product compiled for every target this machine runs: S x and b against the
    // portable fallback's (the last of availableTargets()) within 1e-13 of their largest entry
    // (the targets differ only in how they round: AVX-512's reciprocals to ~1 ulp, the sums' order
    // within a vector). The State has particles across its periodic seam.
    State s;
    const auto x = randomFluidVector(s, 5);
    const std::size_t n = s.ps.size();
    const std::vector<simd::Target> targets = simd::availableTargets();
    ASSERT_GE(targets.size(), 2u);
    std::vector<Real> refY(2 * n), refB;
    for (std::size_t t = targets.size(); t-- > 0;) {
        SCOPED_TRACE(simd::targetName(targets[t]));
        sph::ViscousOperator op(targets[t]);
        op.assemble(s.ps, s.list, sph::CubicSpline2D(s.fp.h), s.eta2(), kDt);
        std::vector<Real> y(2 * n);
        op.apply(x, y);
        if (t + 1 == targets.size()) {
            refY = y;
            refB = op.wallRhs();
            continue;
        }
        Real ys = 0, bs = 0;
        for (std::size_t k = 0; k < 2 * n; ++k) ys = std::max(ys, std::fabs(refY[k])), bs = std::max(bs, std::fabs(refB[k]));
        ASSERT_GT(bs, 0.0);
        for (std::size_t k = 0; k < 2 * n; ++k) {
            ASSERT_NEAR(y[k], refY[k], 1e-13 * ys) << "entry " << k;
            ASSERT_NEAR(op.wallRhs()[k], refB[k], 1e-13 * bs) << "entry " << k;
        }
    }
}

TEST(ViscousOperator, ProductOfTwoVectorsInOnePassIsTwoProducts) {
    // applyTwo (ImplicitViscosity's S v* and S d0 in one pass) gives each product's bits, on
    // every target: the same sums in the same order.
    State s;
    const auto x1 = randomFluidVector(s, 7), x2 = randomFluidVector(s, 8);
    const std::size_t n = s.ps.size();
    for (simd::Target target : simd::availableTargets()) {
        SCOPED_TRACE(simd::targetName(target));
        sph::ViscousOperator op(target);
        op.assemble(s.ps, s.list, sph::CubicSpline2D(s.fp.h), s.eta2(), kDt);
        std::vector<Real> y1(2 * n), y2(2 * n), z1(2 * n), z2(2 * n);
        op.apply(x1, y1);
        op.apply(x2, y2);
        op.applyTwo(x1, z1, x2, z2);
        EXPECT_TRUE(y1 == z1 && y2 == z2);
    }
}

TEST(ViscousOperator, IsTheExplicitPairLoopsLaplacian) {
    // With the walls' extrapolation taken from the velocities themselves, S v - b = m v -
    // dt m a_visc for every fluid particle, a_visc the viscous acceleration of FluidForces (the
    // vector and the scalar loop: rates with the viscous term minus rates without), the walls'
    // extrapolated velocities from WallsAdami2012. Both wall couplings (their lagged parts cancel
    // when the lag is the velocity itself), the operator's kernels on every SIMD target this
    // machine runs (sph/viscous_kernels.cpp). Different orders of the same sums: within 1e-11 of
    // the largest viscous acceleration.
    State s;
    sph::FluidForces with(s.fp);
    sph::FluidParams off = s.fp;
    off.viscousTerm = false;
    sph::FluidForces without(off);
    with.computePressure(s.ps);
    boundary::WallsAdami2012 walls;
    walls.update(s.ps, s.list, with, {});
    const std::size_t n = s.ps.size();
    std::vector<Real> v(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        v[2 * i] = s.wall(i) ? 0.0 : s.ps.vx[i];
        v[2 * i + 1] = s.wall(i) ? 0.0 : s.ps.vy[i];
    }
    for (bool scalar : {false, true}) {
        ParticleSet a = s.ps, b = s.ps;
        with.useScalarPairLoop(scalar);
        without.useScalarPairLoop(scalar);
        with.computeRates(a, s.list);
        without.computeRates(b, s.list);
        Real scale = 0;
        for (std::size_t i = 0; i < n; ++i) scale = std::max({scale, std::fabs(a.ax[i] - b.ax[i]), std::fabs(a.ay[i] - b.ay[i])});
        ASSERT_GT(scale, 0.0);
        for (auto coupling : {sph::WallCoupling::Lagged, sph::WallCoupling::SplitDiagonal})
        for (simd::Target target : simd::availableTargets()) {
            SCOPED_TRACE(simd::targetName(target));
            sph::ViscousOperator op(target);
            op.setWallCoupling(coupling);
            op.assemble(s.ps, s.list, sph::CubicSpline2D(s.fp.h), s.eta2(), kDt);
            std::vector<Real> sv(2 * n);
            op.apply(v, sv);
            for (std::size_t i = 0; i < n; ++i) {
                if (s.wall(i)) continue;
                const Real mi = s.ps.mass[i];
                const Real axImplicit = (mi * v[2 * i] - sv[2 * i] + op.wallRhs()[2 * i]) / (kDt * mi);
                const Real ayImplicit = (mi * v[2 * i + 1] - sv[2 * i + 1] + op.wallRhs()[2 * i + 1]) / (kDt * mi);
                ASSERT_NEAR(axImplicit, a.ax[i] - b.ax[i], 1e-11 * scale) << "particle " << i << (scalar ? " scalar" : "");
                ASSERT_NEAR(ayImplicit, a.ay[i] - b.ay[i], 1e-11 * scale) << "particle " << i << (scalar ? " scalar" : "");
            }
        }
    }
}

TEST(ViscousOperator, PairLoopWithoutItsViscousTermKeepsEverythingElse) {
    // viscousTerm = false takes out exactly the Morris term: the rates (pressure, continuity,
    // repulsion) of the vector and the scalar loop equal the cell-list reference's for the same
    // state with every viscosity 0 (where the term vanishes by definition).
    State s;
    sph::FluidParams off = s.fp;
    off.viscousTerm = false;
    off.setRepulsion(Phase::Plasma, Phase::Wall, {50.0, kDx});
    sph::FluidParams ref = off;
    ref.viscousTerm = true;
    for (std::size_t i = 0; i < s.ps.size(); ++i) s.ps.p[i] = 1e3 * (s.ps.rho[i] / s.ps.rho0[i] - 1.0);
    neighbor::CellList cells;
    cells.build(s.box, 2 * s.fp.h, s.ps.x, s.ps.y);
    ParticleSet inviscid = s.ps;
    std::fill(inviscid.mu.begin(), inviscid.mu.end(), 0.0);
    sph::FluidForces(ref).computeRates(inviscid, cells);
    sph::FluidForces ff(off);
    for (bool scalar : {false, true}) {
        ParticleSet got = s.ps;
        ff.useScalarPairLoop(scalar);
        ff.computeRates(got, s.list);
        Real scale = 0;
        for (std::size_t i = 0; i < got.size(); ++i) scale = std::max({scale, std::fabs(inviscid.ax[i]), std::fabs(inviscid.ay[i])});
        ASSERT_GT(scale, 0.0);
        for (std::size_t i = 0; i < got.size(); ++i) {
            ASSERT_NEAR(got.ax[i], inviscid.ax[i], 1e-12 * scale) << i << (scalar ? " scalar" : "");
            ASSERT_NEAR(got.ay[i], inviscid.ay[i], 1e-12 * scale) << i << (scalar ? " scalar" : "");
            ASSERT_NEAR(got.drho[i], inviscid.drho[i], 1e-12 * std::fabs(inviscid.drho[i]) + 1e-300) << i;
        }
    }
}

TEST(ImplicitViscosity, SolveConservesMomentumAndItsWarmStartIsItsFixedPoint) {
    // Without wall pairs every pair term cancels in sum_i (S v)_i, so sum m v^{n+1} = sum m v*
    // to the solver's tolerance (relative residual 1e-12 here; the fluid rows only: walls moved
    // far away). Solved again from the same v* with the stored a_v, the warm start v* + dt a_v is
    // the solution already: no iteration.
    State s;
    for (std::size_t i = 0; i < s.ps.size(); ++i)
        if (s.wall(i)) s.ps.y[i] = s.ps.y[i] < 0 ? s.box.ylo + 0.01 * kDx : s.box.yhi - 0.01 * kDx;  // out of reach
    s.ps.permute(s.list.sortOrder(s.box, 2 * s.fp.h, 0.1 * s.fp.h, s.ps.x, s.ps.y));
    s.list.build(s.box, 2 * s.fp.h, 0.1 * s.fp.h, s.ps.x, s.ps.y);
    const ParticleSet start = s.ps;
    auto momentum = [](const ParticleSet& ps) {
        Vec2 p{};
        for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.phaseOf(i) != Phase::Wall) p += ps.mass[i] * ps.vel(i);
        return p;
    };
    Real scale = 0;
    for (std::size_t i = 0; i < start.size(); ++i) scale += start.mass[i] * norm(start.vel(i));
    sph::ImplicitViscosity visc;
    const solver::CgSettings cg{1e-12, 1000};
    const auto st = visc.step(s.ps, s.list, sph::CubicSpline2D(s.fp.h), s.eta2(), kDt, cg);
    ASSERT_TRUE(st.converged);
    EXPECT_GT(st.iterations, 3);
    const Vec2 before = momentum(start), after = momentum(s.ps);
    EXPECT_NEAR(after.x, before.x, 1e-10 * scale);
    EXPECT_NEAR(after.y, before.y, 1e-10 * scale);
    // The same v* again, with the a_v just found: converged before the first iteration.
    ParticleSet again = start;
    again.avx = s.ps.avx;
    again.avy = s.ps.avy;
    const auto st2 = visc.step(again, s.list, sph::CubicSpline2D(s.fp.h), s.eta2(), kDt, {1e-8, 1000});
    EXPECT_TRUE(st2.converged);
    EXPECT_EQ(st2.iterations, 0);
}

TEST(ImplicitViscosity, StepIsBitIdenticalOnOneAndTwoThreads) {
    // Above kViscousParallelMinParticles the step opens a region of its own: the slot kernel,
    // the rows and the products shared out between the threads (each row from its own entries)
    // and the solver's sums too (fixed chunks): the velocities, accelerations, iteration count
    // and residual of one step must be the same bits on 1 and 2 threads (issue 14: results
    // independent of the thread count). 26 x 640 = 16,640 particles. (Inside the simulation's
    // step the same code runs on the step's threads: tests/regression's determinism tests.)
    State s(640);
    ASSERT_GE(s.ps.size(), sph::kViscousParallelMinParticles);
    ASSERT_GE(2 * s.ps.size(), solver::kParallelMinEntries);
    const int before = omp_get_max_threads();
    ParticleSet out[2];
    solver::CgStats st[2];
    for (int t : {1, 2}) {
        omp_set_num_threads(t);
        ParticleSet ps = s.ps;
        sph::ImplicitViscosity visc;
        st[t - 1] = visc.step(ps, s.list, sph::CubicSpline2D(s.fp.h), s.eta2(), kDt, {1e-8, 1000});
        out[t - 1] = ps;
    }
    omp_set_num_threads(before);
    ASSERT_TRUE(st[0].converged);
    EXPECT_GT(st[0].iterations, 3);
    EXPECT_EQ(st[0].iterations, st[1].iterations);
    EXPECT_EQ(st[0].residual, st[1].residual);
    EXPECT_TRUE(out[0].vx == out[1].vx && out[0].vy == out[1].vy) << "velocities differ between 1 and 2 threads";
    EXPECT_TRUE(out[0].avx == out[1].avx && out[0].avy == out[1].avy) << "accelerations differ";
}
