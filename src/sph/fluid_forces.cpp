#include "sph/fluid_forces.hpp"

#include <cmath>

#include "core/error.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
// GCC 12 warns inside its own AVX-512 headers (_mm512_undefined_pd; GCC bug 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace rbcsph::sph {

namespace {

/// What the pair loop over a StripList reads: per-particle arrays and constants.
struct PairInputs {
    const Real *x, *y, *vx, *vy, *vvx, *vvy, *m, *mP, *mRho, *muMRho;
    const std::int32_t* phase;
    Real rc2, eta2, invH;
    Real fInA, fInB;  ///< F = fInA + fInB q       for q < 1  (sigma/h^2 (-3 + 2.25 q))
    Real fOut;        ///< F = fOut (2 - q)^2 / r  for q >= 1 (-0.75 sigma/h)
    Real lx, invLx;
};

/// Per i: its own quantities and its row of the repulsion table.
struct PairI {
    Real x, y, vx, vy, pri, iri, mui;
    const std::array<RepulsionMonaghan1994, kPhaseCount>* rep;
};

/// Scalar reference of the pair sums of one particle (any build).
template <bool Wrap>
void pairSumsScalar(const PairInputs& in, const PairI& pi, const neighbor::StripList::Range* rg, std::uint32_t nr,
                    bool rep, Real& drho, Real& ax, Real& ay) {
    Real sr = 0, sx = 0, sy = 0;
    for (std::uint32_t k = 0; k < nr; ++k)
        for (std::uint32_t j = rg[k].begin; j < rg[k].end; ++j) {
            Real dx = pi.x - in.x[j];
            if constexpr (Wrap) dx -= in.lx * std::nearbyint(dx * in.invLx);
            const Real dy = pi.y - in.y[j];
            const Real r2 = dx * dx + dy * dy;
            if (!(r2 < in.rc2 && r2 > 0)) continue;
            const Real r = std::sqrt(r2);
            const Real q = r * in.invH;
            const Real F = q < 1.0 ? in.fInA + in.fInB * q : in.fOut * (2.0 - q) * (2.0 - q) / r;
            const Real dvx = pi.vx - in.vx[j], dvy = pi.vy - in.vy[j];
            sr += F * in.m[j] * (dvx * dx + dvy * dy);
            const Real P = F * (in.m[j] * pi.pri + in.mP[j]);
            const Real V = F * r2 / (r2 + in.eta2) * pi.iri * (pi.mui * in.mRho[j] + in.muMRho[j]);
            Real tx = V * (pi.vx - in.vvx[j]) - P * dx;
            Real ty = V * (pi.vy - in.vvy[j]) - P * dy;
            if (rep) {
                const Real g = (*pi.rep)[static_cast<std::size_t>(in.phase[j])].factor(r2);
                tx += g * dx;
                ty += g * dy;
            }
            sx += tx;
            sy += ty;
        }
    drho = sr;
    ax = sx;
    ay = sy;
}

#if defined(__AVX512F__)
/// The same sums, 8 candidates at a time with lane masks (no branches on the data). 1/sqrt and
/// 1/(r^2 + eta^2) by the 14-bit hardware estimates and two Newton steps (relative error
/// ~1e-16, i.e. round-off).
template <bool Wrap, bool Rep>
void pairSumsAvx512(const PairInputs& in, const PairI& pi, const neighbor::StripList::Range* rg, std::uint32_t nr,
                    Real& drho, Real& ax, Real& ay) {
    const __m512d one = _mm512_set1_pd(1.0), two = _mm512_set1_pd(2.0), half = _mm512_set1_pd(0.5),
                  threeHalves = _mm512_set1_pd(1.5);
    const __m512d xi = _mm512_set1_pd(pi.x), yi = _mm512_set1_pd(pi.y), vxi = _mm512_set1_pd(pi.vx),
                  vyi = _mm512_set1_pd(pi.vy), pri = _mm512_set1_pd(pi.pri), iri = _mm512_set1_pd(pi.iri),
                  mui = _mm512_set1_pd(pi.mui);
    const __m512d rc2 = _mm512_set1_pd(in.rc2), eta2 = _mm512_set1_pd(in.eta2), invH = _mm512_set1_pd(in.invH),
                  fInA = _mm512_set1_pd(in.fInA), fInB = _mm512_set1_pd(in.fInB), fOut = _mm512_set1_pd(in.fOut),
                  lx = _mm512_set1_pd(in.lx), invLx = _mm512_set1_pd(in.invLx), zero = _mm512_setzero_pd();
    __m512d tabD = zero, tabR = zero;
    if constexpr (Rep) {
        const auto& r = *pi.rep;
        tabD = _mm512_setr_pd(r[0].strength, r[1].strength, r[2].strength, r[3].strength, 0, 0, 0, 0);
        tabR = _mm512_setr_pd(r[0].r0 * r[0].r0, r[1].r0 * r[1].r0, r[2].r0 * r[2].r0, r[3].r0 * r[3].r0, 0, 0, 0, 0);
    }
    __m512d sr = zero, sx = zero, sy = zero;
    for (std::uint32_t k = 0; k < nr; ++k) {
        const std::uint32_t e = rg[k].end;
        for (std::uint32_t j = rg[k].begin; j < e; j += 8) {
            const std::uint32_t left = e - j;
            const __mmask8 lanes = left >= 8 ? static_cast<__mmask8>(0xFF) : static_cast<__mmask8>((1u << left) - 1u);
            __m512d dx = _mm512_sub_pd(xi, _mm512_maskz_loadu_pd(lanes, in.x + j));
            if constexpr (Wrap)
                dx = _mm512_fnmadd_pd(
                    lx, _mm512_roundscale_pd(_mm512_mul_pd(dx, invLx), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC),
                    dx);
            const __m512d dy = _mm512_sub_pd(yi, _mm512_maskz_loadu_pd(lanes, in.y + j));
            const __m512d r2raw = _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy));
            const __mmask8 near = _mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(lanes, r2raw, rc2, _CMP_LT_OQ),
                                                          r2raw, zero, _CMP_GT_OQ);
            if (near == 0) continue;
            const __m512d r2 = _mm512_mask_blend_pd(near, one, r2raw);
            // 1/r: estimate, two Newton steps y <- y (3/2 - r2/2 y^2).
            __m512d ir = _mm512_rsqrt14_pd(r2);
            const __m512d hr2 = _mm512_mul_pd(half, r2);
            ir = _mm512_mul_pd(ir, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(ir, ir), threeHalves));
            ir = _mm512_mul_pd(ir, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(ir, ir), threeHalves));
            const __m512d q = _mm512_mul_pd(_mm512_mul_pd(r2, ir), invH);
            const __m512d t = _mm512_sub_pd(two, q);
            const __m512d F = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(q, one, _CMP_LT_OQ),
                                                   _mm512_mul_pd(_mm512_mul_pd(fOut, _mm512_mul_pd(t, t)), ir),
                                                   _mm512_fmadd_pd(fInB, q, fInA));
            const __m512d mj = _mm512_maskz_loadu_pd(near, in.m + j);
            const __m512d dvx = _mm512_sub_pd(vxi, _mm512_maskz_loadu_pd(near, in.vx + j));
            const __m512d dvy = _mm512_sub_pd(vyi, _mm512_maskz_loadu_pd(near, in.vy + j));
            const __m512d Fm = _mm512_mul_pd(F, mj);
            sr = _mm512_mask3_fmadd_pd(Fm, _mm512_fmadd_pd(dvx, dx, _mm512_mul_pd(dvy, dy)), sr, near);
            const __m512d P = _mm512_mul_pd(F, _mm512_fmadd_pd(mj, pri, _mm512_maskz_loadu_pd(near, in.mP + j)));
            // 1/(r^2 + eta^2): estimate, two Newton steps z <- z + z (1 - d z).
            const __m512d d = _mm512_add_pd(r2, eta2);
            __m512d z = _mm512_rcp14_pd(d);
            z = _mm512_fmadd_pd(z, _mm512_fnmadd_pd(d, z, one), z);
            z = _mm512_fmadd_pd(z, _mm512_fnmadd_pd(d, z, one), z);
            const __m512d V = _mm512_mul_pd(
                _mm512_mul_pd(_mm512_mul_pd(F, r2), _mm512_mul_pd(z, iri)),
                _mm512_fmadd_pd(mui, _mm512_maskz_loadu_pd(near, in.mRho + j), _mm512_maskz_loadu_pd(near, in.muMRho + j)));
            __m512d tx = _mm512_fnmadd_pd(P, dx, _mm512_mul_pd(V, _mm512_sub_pd(vxi, _mm512_maskz_loadu_pd(near, in.vvx + j))));
            __m512d ty = _mm512_fnmadd_pd(P, dy, _mm512_mul_pd(V, _mm512_sub_pd(vyi, _mm512_maskz_loadu_pd(near, in.vvy + j))));
            if constexpr (Rep) {
                const __m512i ph = _mm512_cvtepi32_epi64(_mm256_maskz_loadu_epi32(near, in.phase + j));
                const __m512d r0sq = _mm512_permutexvar_pd(ph, tabR);
                const __mmask8 close = _mm512_mask_cmp_pd_mask(near, r2, r0sq, _CMP_LT_OQ);
                if (close != 0) {
                    const __m512d ir2 = _mm512_mul_pd(ir, ir);
                    const __m512d s2 = _mm512_mul_pd(r0sq, ir2);
                    const __m512d s4 = _mm512_mul_pd(s2, s2);
                    const __m512d br = _mm512_fmsub_pd(_mm512_mul_pd(s4, s4), s4, s4);
                    const __m512d g = _mm512_mul_pd(_mm512_mul_pd(_mm512_permutexvar_pd(ph, tabD), br), ir2);
                    tx = _mm512_mask3_fmadd_pd(g, dx, tx, close);
                    ty = _mm512_mask3_fmadd_pd(g, dy, ty, close);
                }
            }
            sx = _mm512_mask_add_pd(sx, near, sx, tx);
            sy = _mm512_mask_add_pd(sy, near, sy, ty);
        }
    }
    drho = _mm512_reduce_add_pd(sr);
    ax = _mm512_reduce_add_pd(sx);
    ay = _mm512_reduce_add_pd(sy);
}
#endif

}  // namespace

void FluidForces::computePressure(ParticleSet& ps) const {
    const std::size_t n = ps.size();
    const Eos eos = params_.eos;
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const auto ph = static_cast<std::size_t>(ps.phase[i]);
        if (ph != static_cast<std::size_t>(Phase::Wall)) ps.p[i] = eos.pressure(ps.rho[i], params_.phases.rho0[ph]);
    }
}

void FluidForces::computeRates(ParticleSet& ps, const neighbor::CellList& cells) {
    RBCSPH_CHECK_GE(cells.cutoff(), kernel_.support() * (1.0 - 1e-12));
    const std::size_t n = ps.size();
    pOverRho2_.resize(n);
    invRho_.resize(n);
    mu_.resize(n);
    // Once per particle: p/rho^2, 1/rho, mu (STYLE: EOS and 1/rho once per particle).
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const Real ir = 1.0 / ps.rho[i];
        invRho_[i] = ir;
        pOverRho2_[i] = ps.p[i] * ir * ir;
        mu_[i] = params_.phases.mu[static_cast<std::size_t>(ps.phase[i])];
    }
    const Real* x = ps.x.data();
    const Real* y = ps.y.data();
    const Real* vx = ps.vx.data();
    const Real* vy = ps.vy.data();
    const Real* wvx = ps.wvx.data();
    const Real* wvy = ps.wvy.data();
    const Real* m = ps.mass.data();
    const std::int32_t* phase = ps.phase.data();
    const Real eta2 = params_.etaFactor * params_.h * params_.h;
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    const CubicSpline2D kern = kernel_;
    const auto repulsion = params_.repulsion;

#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        if (phase[i] == wall) { ps.drho[i] = 0; ps.ax[i] = 0; ps.ay[i] = 0; continue; }
        const Real vxi = vx[i], vyi = vy[i];
        const Real pri = pOverRho2_[i], iri = invRho_[i], mui = mu_[i];
        const auto& repRow = repulsion[static_cast<std::size_t>(phase[i])];
        Real drho = 0, axi = 0, ayi = 0;
        cells.forEachNeighbor(i, x, y, [&](std::uint32_t j, Real dx, Real dy, Real r2) {
            const Real r = std::sqrt(r2);
            const Real F = kern.gradFactor(r);  // grad_i W = F (dx, dy)
            const Real mj = m[j];
            const bool jw = phase[j] == wall;
            // Continuity: wall j moves with its prescribed velocity.
            const Real dvx = vxi - vx[j], dvy = vyi - vy[j];
            drho += mj * F * (dvx * dx + dvy * dy);
            // Pressure.
            const Real pterm = -mj * (pri + pOverRho2_[j]) * F;
            // Viscosity (Morris 1997): r_ij . grad W = F r^2; wall j uses its extrapolated velocity.
            const Real dvxv = jw ? vxi - wvx[j] : dvx;
            const Real dvyv = jw ? vyi - wvy[j] : dvy;
            const Real visc = mj * (mui + mu_[j]) * F * r2 * iri * invRho_[j] / (r2 + eta2);
            axi += pterm * dx + visc * dvxv;
            ayi += pterm * dy + visc * dvyv;
            const RepulsionMonaghan1994& rep = repRow[static_cast<std::size_t>(phase[j])];
            if (rep.strength > 0) {
                const Real g = rep.factor(r2);
                axi += g * dx;
                ayi += g * dy;
            }
        });
        ps.drho[i] = drho;
        ps.ax[i] = axi;
        ps.ay[i] = ayi;
    }
}

void FluidForces::computeRates(ParticleSet& ps, const neighbor::StripList& list) {
    RBCSPH_CHECK_GE(list.cutoff(), kernel_.support() * (1.0 - 1e-12));
    RBCSPH_CHECK_EQ(list.size(), ps.size());
    const std::size_t n = ps.size();
    for (auto* v : {&pOverRho2_, &invRho_, &mu_, &vvx_, &vvy_, &mP_, &mRho_, &muMRho_}) v->resize(n);
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    // Once per particle: p/rho^2, 1/rho, mu, and the j-side products (no divisions in the loop).
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const Real ir = 1.0 / ps.rho[i];
        const Real mu = params_.phases.mu[static_cast<std::size_t>(ps.phase[i])];
        invRho_[i] = ir;
        pOverRho2_[i] = ps.p[i] * ir * ir;
        mu_[i] = mu;
        mP_[i] = ps.mass[i] * pOverRho2_[i];
        mRho_[i] = ps.mass[i] * ir;
        muMRho_[i] = mu * mRho_[i];
        const bool w = ps.phase[i] == wall;
        vvx_[i] = w ? ps.wvx[i] : ps.vx[i];
        vvy_[i] = w ? ps.wvy[i] : ps.vy[i];
    }
    const CubicSpline2D& k = kernel_;
    PairInputs in{ps.x.data(), ps.y.data(), ps.vx.data(), ps.vy.data(), vvx_.data(), vvy_.data(), ps.mass.data(),
                  mP_.data(), mRho_.data(), muMRho_.data(), ps.phase.data(),
                  list.cutoff() < k.support() ? list.cutoff() * list.cutoff() : k.support() * k.support(),
                  params_.etaFactor * params_.h * params_.h, k.invH, -3.0 * k.sigma * k.invH * k.invH,
                  2.25 * k.sigma * k.invH * k.invH, -0.75 * k.sigma * k.invH, list.box().lx(), 1.0 / list.box().lx()};
    std::array<bool, kPhaseCount> repRow{};
    for (std::size_t a = 0; a < kPhaseCount; ++a)
        for (std::size_t b = 0; b < kPhaseCount; ++b) repRow[a] = repRow[a] || params_.repulsion[a][b].strength > 0;

#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        if (ps.phase[i] == wall) { ps.drho[i] = 0; ps.ax[i] = 0; ps.ay[i] = 0; continue; }
        const auto ph = static_cast<std::size_t>(ps.phase[i]);
        const PairI pi{ps.x[i], ps.y[i], ps.vx[i], ps.vy[i], pOverRho2_[i], invRho_[i], mu_[i], &params_.repulsion[ph]};
        const bool wrap = list.nearEdge(i), rep = repRow[ph];
        Real drho = 0, ax = 0, ay = 0;
#if defined(__AVX512F__)
        if (wrap) {
            if (rep) pairSumsAvx512<true, true>(in, pi, list.ranges(i), list.rangeCount(i), drho, ax, ay);
            else pairSumsAvx512<true, false>(in, pi, list.ranges(i), list.rangeCount(i), drho, ax, ay);
        } else {
            if (rep) pairSumsAvx512<false, true>(in, pi, list.ranges(i), list.rangeCount(i), drho, ax, ay);
            else pairSumsAvx512<false, false>(in, pi, list.ranges(i), list.rangeCount(i), drho, ax, ay);
        }
#else
        if (wrap) pairSumsScalar<true>(in, pi, list.ranges(i), list.rangeCount(i), rep, drho, ax, ay);
        else pairSumsScalar<false>(in, pi, list.ranges(i), list.rangeCount(i), rep, drho, ax, ay);
#endif
        ps.drho[i] = drho;
        ps.ax[i] = ax;
        ps.ay[i] = ay;
    }
}

}  // namespace rbcsph::sph
