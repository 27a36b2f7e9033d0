// The solver module (issue 14; solver/cg.hpp, solver/reduction.hpp), apart from any physics:
// Jacobi-preconditioned conjugate gradients on a symmetric positive definite tridiagonal system
// with a varying diagonal (a 1D diffusion step, backward Euler, with a contrast of 20 in the
// diffusivity), against the direct solution; its stopping rule, warm start, zero right-hand
// side and the report of a solve that does not converge; the fixed-order sums, whose result and
// the iterates must not depend on the thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <vector>

#include "solver/cg.hpp"
#include "solver/reduction.hpp"

using namespace rbcsph;

namespace {
/// A = I + c L, L the 1D Laplacian (Dirichlet) with diffusivity 1 in the first half and 20 in the
/// second (harmonic mean on the edges): tridiagonal, symmetric, diagonally dominant.
class Tridiagonal final : public solver::LinearOperator {
public:
    explicit Tridiagonal(std::size_t n, Real c = 8.0) : d_(n), e_(n, 0.0) {
        for (std::size_t k = 0; k + 1 < n; ++k) {
            const Real ka = k < n / 2 ? 1.0 : 20.0, kb = k + 1 < n / 2 ? 1.0 : 20.0;
            e_[k] = -c * 2 * ka * kb / (ka + kb);  // the edge k, k + 1
        }
        for (std::size_t k = 0; k < n; ++k) d_[k] = 1.0 - (k > 0 ? e_[k - 1] : -c) - (k + 1 < n ? e_[k] : -c);
    }
    std::size_t size() const override { return d_.size(); }
    // Out of line: the solver's calls and the tests' own reach the same machine code (an
    // inlined copy may place fused multiply-adds differently in a build for FMA targets, and
    // the tests compare results bit for bit).
    [[gnu::noinline]] void apply(std::span<const Real> x, std::span<Real> y) override {
        ++products;
        const std::size_t n = d_.size();
        for (std::size_t k = 0; k < n; ++k)
            y[k] = d_[k] * x[k] + (k > 0 ? e_[k - 1] * x[k - 1] : 0.0) + (k + 1 < n ? e_[k] * x[k + 1] : 0.0);
    }
    void diagonal(std::span<Real> d) const override { std::copy(d_.begin(), d_.end(), d.begin()); }
    /// The direct solution (Thomas algorithm).
    std::vector<Real> solveDirect(const std::vector<Real>& b) const {
        const std::size_t n = d_.size();
        std::vector<Real> c(n), x(n), dd(d_);
        x = b;
        for (std::size_t k = 1; k < n; ++k) {
            const Real f = e_[k - 1] / dd[k - 1];
            dd[k] -= f * e_[k - 1];
            x[k] -= f * x[k - 1];
        }
        for (std::size_t k = n; k-- > 0;) x[k] = (x[k] - (k + 1 < n ? e_[k] * x[k + 1] : 0.0)) / dd[k];
        return x;
    }
    int products = 0;

private:
    std::vector<Real> d_, e_;
};

std::vector<Real> randomVector(std::size_t n, unsigned seed) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<Real> u(-1.0, 1.0);
    std::vector<Real> v(n);
    for (Real& x : v) x = u(gen);
    return v;
}

Real norm2(const std::vector<Real>& v) {
    Real s = 0;
    for (Real x : v) s += x * x;
    return std::sqrt(s);
}
}  // namespace

TEST(ConjugateGradients, ReachesItsToleranceAndTheDirectSolution) {
    // 5,000 unknowns (several reduction chunks). The true residual ||b - A x|| is within 1e-3 of
    // the recurrence's (round-off), below tolerance ||b||; the error is below cond(A) x tolerance
    // (cond < 1 + 4 x 8 x 20 = 641 for this A).
    Tridiagonal A(5000);
    const auto b = randomVector(5000, 1);
    std::vector<Real> x(5000, 0.0);
    solver::CgWorkspace w;
    const solver::CgStats st = solver::solveCg(A, b, x, {1e-10, 2000}, w);
    ASSERT_TRUE(st.converged);
    EXPECT_GT(st.iterations, 10);
    EXPECT_LE(st.residual, 1e-10);
    std::vector<Real> ax(5000), r(5000);
    A.apply(x, ax);
    for (std::size_t k = 0; k < r.size(); ++k) r[k] = b[k] - ax[k];
    EXPECT_LE(norm2(r), 1.001e-10 * norm2(b));
    EXPECT_NEAR(norm2(r) / norm2(b), st.residual, 1e-3 * st.residual);
    const auto xd = A.solveDirect(b);
    std::vector<Real> e(5000);
    for (std::size_t k = 0; k < e.size(); ++k) e[k] = x[k] - xd[k];
    EXPECT_LE(norm2(e), 641 * 1e-10 * norm2(xd));
}

TEST(ConjugateGradients, WarmStartZeroRightHandSideAndFailureAreReported) {
    Tridiagonal A(3000);
    const auto b = randomVector(3000, 2);
    solver::CgWorkspace w;
    // From the direct solution: converged before any iteration (one product, the residual's).
    auto x = A.solveDirect(b);
    A.products = 0;
    auto st = solver::solveCg(A, b, x, {1e-8, 100}, w);
    EXPECT_TRUE(st.converged);
    EXPECT_EQ(st.iterations, 0);
    EXPECT_EQ(A.products, 1);
    // b = 0: x = 0 exactly, whatever the guess.
    const std::vector<Real> zero(3000, 0.0);
    x = b;
    st = solver::solveCg(A, zero, x, {1e-8, 100}, w);
    EXPECT_TRUE(st.converged);
    EXPECT_EQ(st.residual, 0.0);
    for (Real v : x) ASSERT_EQ(v, 0.0);
    // Two iterations cannot reach 1e-12 from zero: not converged, the residual says how far.
    x.assign(3000, 0.0);
    st = solver::solveCg(A, b, x, {1e-12, 2}, w);
    EXPECT_FALSE(st.converged);
    EXPECT_EQ(st.iterations, 2);
    EXPECT_GT(st.residual, 1e-12);
    EXPECT_LT(st.residual, 1.0);
}

TEST(ConjugateGradients, AGivenInitialResidualSavesAProductAndChangesNothingElse) {
    // The caller's r0 = b - A x0 (ImplicitViscosity computes A x0 with another product): the
    // same iterates, count and residual bit for bit as the solver's own r0, one product fewer.
    Tridiagonal A(3000);
    const auto b = randomVector(3000, 6), x0 = randomVector(3000, 7);
    std::vector<Real> ax(3000), r0(3000);
    A.apply(x0, ax);
    for (std::size_t k = 0; k < 3000; ++k) r0[k] = b[k] - ax[k];
    solver::CgWorkspace w;
    std::vector<Real> x = x0, y = x0;
    A.products = 0;
    const auto own = solver::solveCg(A, b, x, {1e-9, 500}, w);
    const long ownProducts = A.products;
    A.products = 0;
    const auto given = solver::solveCg(A, b, y, {1e-9, 500}, w, r0);
    EXPECT_TRUE(own.converged);
    EXPECT_GT(own.iterations, 5);
    EXPECT_EQ(given.iterations, own.iterations);
    EXPECT_EQ(given.residual, own.residual);
    EXPECT_TRUE(x == y);
    EXPECT_EQ(A.products, ownProducts - 1);
}

TEST(ConjugateGradients, AbsoluteFloorStopsWhereTheRelativeRuleWouldChaseRoundOff) {
    // CgSettings::absoluteResidual: the solve stops once ||r|| <= max(tol ||b||, floor). A floor
    // above the initial residual stops it before any iteration (converged, x untouched); a floor
    // of 0 (the default) leaves the relative rule alone (the same iterates as without it).
    Tridiagonal A(2000);
    const auto b = randomVector(2000, 5);
    solver::CgWorkspace w;
    std::vector<Real> x(2000, 0.0);
    solver::CgSettings s{1e-12, 500};
    s.absoluteResidual = 2 * norm2(b);  // ||b - A 0|| = ||b|| is below it
    auto st = solver::solveCg(A, b, x, s, w);
    EXPECT_TRUE(st.converged);
    EXPECT_EQ(st.iterations, 0);
    for (Real v : x) ASSERT_EQ(v, 0.0);
    // A floor of 1e-6 ||b||: stops at a residual between the floor's and the tolerance's, before
    // the plain 1e-12 solve does.
    s.absoluteResidual = 1e-6 * norm2(b);
    st = solver::solveCg(A, b, x, s, w);
    EXPECT_TRUE(st.converged);
    EXPECT_LE(st.residual, 1e-6);
    std::vector<Real> y(2000, 0.0);
    const auto plain = solver::solveCg(A, b, y, {1e-12, 500}, w);
    EXPECT_TRUE(plain.converged);
    EXPECT_LT(st.iterations, plain.iterations);
}

TEST(FixedOrderSums, DotAndTheSolveDoNotDependOnTheThreadCount) {
    // 300,000 entries (a solve: 40,000): above kParallelMinEntries, so the chunks are summed by
    // several threads. The dot product equals the serial chunk-by-chunk sum bit for bit with 1
    // and 2 threads, and a solve gives the same iterates and count.
    const std::size_t n = 300000;
    ASSERT_GT(n, solver::kParallelMinEntries);
    const auto a = randomVector(n, 3), b = randomVector(n, 4);
    // The order of solver/reduction.hpp, written out: per chunk four partial sums of the
    // entries 0, 1, 2, 3 mod 4 from the chunk's start, (s0 + s1) + (s2 + s3), chunks in order.
    // The products first, rounded (the solver is built without fused multiply-adds,
    // src/CMakeLists.txt; this file may not be).
    std::vector<Real> products(n);
    for (std::size_t k = 0; k < n; ++k) products[k] = a[k] * b[k];
    Real serial = 0;
    for (std::size_t c = 0; c * solver::kReductionChunk < n; ++c) {
        Real s[4] = {0, 0, 0, 0};
        const std::size_t k0 = c * solver::kReductionChunk;
        for (std::size_t k = k0; k < std::min(n, (c + 1) * solver::kReductionChunk); ++k) s[(k - k0) % 4] += products[k];
        serial += (s[0] + s[1]) + (s[2] + s[3]);
    }
    const int before = omp_get_max_threads();
    std::vector<Real> xs[2];
    int its[2];
    for (int t : {1, 2}) {
        omp_set_num_threads(t);
        EXPECT_EQ(solver::dot(a, b), serial) << t << " threads";
        const std::size_t m = 40000;
        Tridiagonal A(m);
        std::vector<Real> x(m, 0.0);
        solver::CgWorkspace w;
        its[t - 1] = solver::solveCg(A, std::span<const Real>(a.data(), m), x, {1e-6, 5000}, w).iterations;
        xs[t - 1] = x;
    }
    omp_set_num_threads(before);
    EXPECT_EQ(its[0], its[1]);
    EXPECT_TRUE(xs[0] == xs[1]) << "iterates differ between 1 and 2 threads";
}
