#include "solver/cg.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "solver/reduction.hpp"

namespace rbcsph::solver {

namespace {
/// One pass over [0, n) that writes through f(k, s0, s1) and sums two quantities per entry, each
/// in the fixed order of reduction.hpp.
template <class F>
void chunkedPass2(std::size_t n, std::vector<Real>& partials, Real& s0, Real& s1, F&& f) {
    const std::size_t chunks = (n + kReductionChunk - 1) / kReductionChunk;
    partials.assign(2 * chunks, 0.0);
    Real* part = partials.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMinEntries)
    for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t k0 = c * kReductionChunk;
        const std::size_t k1 = k0 + kReductionChunk < n ? k0 + kReductionChunk : n;
        Real a[4] = {0, 0, 0, 0}, b[4] = {0, 0, 0, 0};
        std::size_t k = k0;
        for (; k + 4 <= k1; k += 4) {
            f(k, a[0], b[0]);
            f(k + 1, a[1], b[1]);
            f(k + 2, a[2], b[2]);
            f(k + 3, a[3], b[3]);
        }
        for (std::size_t u = 0; k < k1; ++k, ++u) f(k, a[u], b[u]);
        part[2 * c] = combine(a);
        part[2 * c + 1] = combine(b);
    }
    s0 = 0;
    s1 = 0;
    for (std::size_t c = 0; c < chunks; ++c) {
        s0 += part[2 * c];
        s1 += part[2 * c + 1];
    }
}
}  // namespace

CgStats solveCg(LinearOperator& A, std::span<const Real> b, std::span<Real> x, const CgSettings& settings,
                CgWorkspace& w, std::span<const Real> initialResidual) {
    const std::size_t n = A.size();
    RBCSPH_CHECK_EQ(b.size(), n);
    RBCSPH_CHECK_EQ(x.size(), n);
    RBCSPH_CHECK_GT(settings.tolerance, 0.0);
    for (auto* v : {&w.r, &w.z, &w.p, &w.q, &w.invDiag}) v->resize(n);
    A.diagonal(w.invDiag);
    Real* __restrict id = w.invDiag.data();
    for (std::size_t k = 0; k < n; ++k) {
        RBCSPH_CHECK_GT(id[k], 0.0);  // an SPD operator has a positive diagonal
        id[k] = 1.0 / id[k];
    }
    const Real* __restrict bp = b.data();
    const Real bb = chunkedSum(n, [bp](std::size_t k) { return bp[k] * bp[k]; }, w.partials);
    CgStats st;
    if (bb == 0) {
        for (Real& v : x) v = 0;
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
    else A.apply(x, w.q);
    const Real* __restrict r0 = initialResidual.data();
    Real rr = 0, rz = 0;
    chunkedPass2(n, w.partials, rr, rz, [&](std::size_t k, Real& a, Real& c) {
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
        A.apply(w.p, w.q);
        ++st.iterations;
        const Real pq = chunkedSum(n, [p, q](std::size_t k) { return p[k] * q[k]; }, w.partials);
        if (!(pq > 0) || !std::isfinite(pq)) break;  // not positive definite, or NaN
        const Real alpha = rz / pq;
        Real rzNew = 0;
        chunkedPass2(n, w.partials, rr, rzNew, [&](std::size_t k, Real& a, Real& c) {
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
#pragma omp parallel for simd schedule(static) if (n >= kParallelMinEntries)
        for (std::size_t k = 0; k < n; ++k) p[k] = z[k] + beta * p[k];
    }
    st.residual = std::sqrt(rr / bb);
    st.converged = rr <= tol2;
    return st;
}

}  // namespace rbcsph::solver
