#include "solver/cg.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/team.hpp"
#include "solver/reduction.hpp"

namespace rbcsph::solver {

namespace {
/// One pass over [0, n) in the fixed chunks of reduction.hpp, shared out between the team's
/// threads: f(k, s0, s1) writes entry k and adds to two sums, each chunk's in the fixed order;
/// then every thread adds the chunks' sums (partials: 2 per chunk) in chunk order itself.
template <class F>
void teamPass2(std::size_t n, Real* part, Real& s0, Real& s1, F&& f) {
    const std::size_t chunks = (n + kReductionChunk - 1) / kReductionChunk;
    teamFor(chunks, [&](std::size_t c) {
        const std::size_t k0 = c * kReductionChunk;
        const std::size_t k1 = k0 + kReductionChunk < n ? k0 + kReductionChunk : n;
        Real a[4], b[4];
        chunkPartials2(k0, k1, a, b, f);
        part[2 * c] = combine(a);
        part[2 * c + 1] = combine(b);
    });
    s0 = 0;
    s1 = 0;
    for (std::size_t c = 0; c < chunks; ++c) {
        s0 += part[2 * c];
        s1 += part[2 * c + 1];
    }
}

/// sum_k f(k) the same way (partials: 2 per chunk, the second unused).
template <class F>
Real teamSum(std::size_t n, Real* part, F&& f) {
    Real s = 0, unused = 0;
    teamPass2(n, part, s, unused, [&f](std::size_t k, Real& a, Real&) { a += f(k); });
    return s;
}

/// y = A x by the team: an operator that shares its product out itself, or one thread.
void teamApply(LinearOperator& A, std::span<const Real> x, std::span<Real> y) {
    if (A.sharesWork()) {
        A.apply(x, y);
        return;
    }
    teamSingle([&] { A.apply(x, y); });
}

/// The solve, run by every thread of a team (or by one): the same iterates on every thread.
/// Two buffers of partial sums in turn (the dot products', the fused pass's), so that no thread
/// writes a buffer another may still be reading.
CgStats solveTeam(LinearOperator& A, std::span<const Real> b, std::span<Real> x, const CgSettings& settings,
                  CgWorkspace& w, std::span<const Real> initialResidual) {
    const std::size_t n = A.size();
    const std::size_t chunks = (n + kReductionChunk - 1) / kReductionChunk;
    teamSingle([&] {
        for (auto* v : {&w.r, &w.z, &w.p, &w.q, &w.invDiag}) v->resize(n);
        w.partials.assign(4 * chunks, 0.0);
    });
    // The Jacobi preconditioner, shared out (on one thread it was a serial part of every step's
    // solve that the other threads waited for).
    if (A.sharesWork()) A.diagonal(w.invDiag);
    else teamSingle([&] { A.diagonal(w.invDiag); });
    Real* __restrict partA = w.partials.data();
    Real* __restrict partB = w.partials.data() + 2 * chunks;
    Real* __restrict id = w.invDiag.data();
    // (In partB: the next sum, b's norm, writes partA while a thread may still read these.)
    const Real notPositive = teamSum(n, partB, [id](std::size_t k) {
        const Real d = id[k];
        id[k] = 1.0 / d;
        return d > 0 ? 0.0 : 1.0;  // NaN too
    });
    RBCSPH_CHECK(notPositive == 0 && "an SPD operator has a positive diagonal");
    const Real* __restrict bp = b.data();
    const Real bb = teamSum(n, partA, [bp](std::size_t k) { return bp[k] * bp[k]; });
    CgStats st;
    if (bb == 0) {
        teamFor(n, [&](std::size_t k) { x[k] = 0; });
        st.converged = true;
        return st;
    }
    Real* __restrict xp = x.data();
    Real* __restrict r = w.r.data();
    Real* __restrict z = w.z.data();
    Real* __restrict p = w.p.data();
    Real* __restrict q = w.q.data();
    // r = b - A x0 (given, or computed here), z = M^-1 r, p = z.
    const bool given = !initialResidual.empty();
    if (given) RBCSPH_CHECK_EQ(initialResidual.size(), n);
    else teamApply(A, x, w.q);
    const Real* __restrict r0 = initialResidual.data();
    Real rr = 0, rz = 0;
    teamPass2(n, partB, rr, rz, [&](std::size_t k, Real& a, Real& c) {
        const Real rk = given ? r0[k] : bp[k] - q[k];
        const Real zk = id[k] * rk;
        r[k] = rk;
        z[k] = zk;
        p[k] = zk;
        a += rk * rk;
        c += rk * zk;
    });
    const Real tol2 = std::max(settings.tolerance * settings.tolerance * bb,
                               settings.absoluteResidual * settings.absoluteResidual);
    while (!(rr <= tol2)) {
        if (st.iterations >= settings.maxIterations || !std::isfinite(rr)) break;
        teamApply(A, w.p, w.q);
        ++st.iterations;
        const Real pq = teamSum(n, partA, [p, q](std::size_t k) { return p[k] * q[k]; });
        if (!(pq > 0) || !std::isfinite(pq)) break;  // not positive definite, or NaN
        const Real alpha = rz / pq;
        Real rzNew = 0;
        teamPass2(n, partB, rr, rzNew, [&](std::size_t k, Real& a, Real& c) {
            xp[k] += alpha * p[k];
            const Real rk = r[k] - alpha * q[k];
            const Real zk = id[k] * rk;
            r[k] = rk;
            z[k] = zk;
            a += rk * rk;
            c += rk * zk;
        });
        const Real beta = rzNew / rz;
        rz = rzNew;
        // teamFor's loop with `simd` (a plain vector update).
#pragma omp for simd schedule(static) nowait
        for (std::size_t k = 0; k < n; ++k) p[k] = z[k] + beta * p[k];
        teamBarrier();
    }
    st.residual = std::sqrt(rr / bb);
    st.converged = rr <= tol2;
    return st;
}
}  // namespace

CgStats solveCg(LinearOperator& A, std::span<const Real> b, std::span<Real> x, const CgSettings& settings,
                CgWorkspace& w, std::span<const Real> initialResidual) {
    RBCSPH_CHECK_EQ(b.size(), A.size());
    RBCSPH_CHECK_EQ(x.size(), A.size());
    RBCSPH_CHECK_GT(settings.tolerance, 0.0);
    return asTeam(A.size() >= kParallelMinEntries, [&] { return solveTeam(A, b, x, settings, w, initialResidual); });
}

}  // namespace rbcsph::solver
