#include "sph/fluid_forces.hpp"

#include <array>
#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "neighbor/batch_avx512.hpp"
#include "sph/viscosity_morris1997.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

#if defined(__AVX512F__)
#include <immintrin.h>
// GCC 12 warns inside its own AVX-512 headers (_mm512_undefined_pd; GCC bug 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

namespace rbcsph::sph {

namespace {

/// What the half-list pair loop reads and writes: per-particle arrays and constants.
struct PairInputs {
    const Real *x, *y, *vx, *vy, *wvx, *wvy, *m, *pr, *ir, *muIr;
    const Real* mu;  ///< the materials' viscosities, for the interface factor (issue 14)
    const std::int32_t* phase;
    Real *drho, *ax, *ay;
    Real rc2, eta2, invH;
    Real fInA, fInB;  ///< F = fInA + fInB q       for q < 1  (sigma/h^2 (-3 + 2.25 q))
    Real fOut;        ///< F = fOut (2 - q)^2 / r  for q >= 1 (-0.75 sigma/h)
    Real lx, invLx;
};

/// The repulsion a particle of one phase feels from (D) and exerts on (Dj) each phase, and the
/// squared cut-off of each pair (FluidParams::repulsion, one row per phase).
struct RepRow {
    std::array<Real, kPhaseCount> D{}, Dj{}, r0sq{};
};

/// Per i: its own quantities and its repulsion row.
struct PairI {
    Real x, y, vx, vy, vvx, vvy, m, pr, ir, mu;
    Real muMaterial;  ///< i's viscosity for the interface factor (mu is 0 when the loop has no viscous term)
    bool wall;
    const RepRow* rep;
};

constexpr auto kWall = static_cast<std::int32_t>(Phase::Wall);

/// Scalar reference of one particle's half-list pairs (any build; the vector loop's lanes in
/// the same formula).
template <bool Wrap>
void pairHalfScalar(const PairInputs& in, const PairI& pi, const neighbor::StripList::Batch* bt, std::uint32_t nb,
                    Real& drho, Real& ax, Real& ay) {
    Real sr = 0, sx = 0, sy = 0;
    for (std::uint32_t k = 0; k < nb; ++k)
        for (std::uint32_t lane = 0; lane < 8; ++lane) {
            if (!(bt[k].mask() >> lane & 1u)) continue;
            const std::uint32_t j = bt[k].index(lane);
            const bool jw = in.phase[j] == kWall;
            if (pi.wall && jw) continue;
            Real dx = pi.x - in.x[j];
            if constexpr (Wrap) dx -= in.lx * std::nearbyint(dx * in.invLx);
            const Real dy = pi.y - in.y[j];
            const Real r2 = dx * dx + dy * dy;
            if (!(r2 < in.rc2 && r2 > 0)) continue;
            const Real r = std::sqrt(r2);
            const Real q = r * in.invH;
            const Real F = q < 1.0 ? in.fInA + in.fInB * q : in.fOut * (2.0 - q) * (2.0 - q) / r;
            const Real C = F * ((pi.vx - in.vx[j]) * dx + (pi.vy - in.vy[j]) * dy);
            const Real P = F * (pi.pr + in.pr[j]);
            // Issue 14: times the interface factor s_ij (1 for equal viscosities; viscosity_morris1997.hpp).
            const Real V = F * r2 / (r2 + in.eta2) * pi.ir * (pi.mu * in.ir[j] + in.muIr[j]) *
                           interfaceViscosityFactor(pi.muMaterial, in.mu[j]);
            // The viscous term takes a wall's extrapolated velocity (Adami 2012).
            const Real tx = V * (pi.vvx - (jw ? in.wvx[j] : in.vx[j])) - P * dx;
            const Real ty = V * (pi.vvy - (jw ? in.wvy[j] : in.vy[j])) - P * dy;
            Real gi = 0, gj = 0;
            const auto b = static_cast<std::size_t>(in.phase[j]);
            if (r2 < pi.rep->r0sq[b]) {
                const Real s2 = pi.rep->r0sq[b] / r2, s4 = s2 * s2;
                const Real g = (s4 * s4 * s4 - s4) / r2;
                gi = pi.rep->D[b] * g;
                gj = pi.rep->Dj[b] * g;
            }
            const Real mj = in.m[j];
            sr += mj * C;
            sx += mj * tx + gi * dx;
            sy += mj * ty + gi * dy;
            if (!jw) {
                in.drho[j] += pi.m * C;
                in.ax[j] -= pi.m * tx + gj * dx;
                in.ay[j] -= pi.m * ty + gj * dy;
            }
        }
    drho = sr;
    ax = sx;
    ay = sy;
}

#if defined(__AVX512F__)
/// Particles [i0, i1) of one phase and one variant (FluidForces' flags), with their batches
/// from `bt` on (consecutive particles' batches are consecutive).
struct PairRun {
    std::size_t i0, i1;
    const neighbor::StripList::Batch* bt;
    const std::uint32_t* batchStart;  ///< particle i's batches: [batchStart[i], batchStart[i + 1])
    const RepRow* rep;
    Real mu;  ///< i's viscosity in the viscous term (0 when the loop has none)
    Real muMaterial;  ///< i's viscosity for the interface factor (issue 14)
    bool wall;
};

/// The same pairs, 8 lanes at a time with lane masks (no branches on the data): the i sums in
/// registers, the j contributions added to memory at once (masked stores of the two windows).
/// 1/sqrt and 1/(r^2 + eta^2) by the 14-bit hardware estimates and two Newton steps (relative
/// error ~1e-16, i.e. round-off). Rep: some pair of i has repulsion wired; Walls: i is a wall
/// or has wall candidates (wall-wall pairs skipped, walls' own rates left alone, their
/// extrapolated velocity in the viscous term); Uniform: every candidate has i's mass and
/// viscosity (m_j = m_i: i's and j's shares are the same products). One call runs a whole
/// run of particles, so the constants are set up once per run, not once per particle.
template <bool Wrap, bool Rep, bool Walls, bool Uniform>
void pairHalfAvx512(const PairInputs& in, const PairRun& run) {
    // Local, unaliased copies: the stores to the rates cannot change them, so they stay in
    // registers across the batches.
    const Real* __restrict xs = in.x;
    const Real* __restrict ys = in.y;
    const Real* __restrict vxs = in.vx;
    const Real* __restrict vys = in.vy;
    const Real* __restrict wvxs = in.wvx;
    const Real* __restrict wvys = in.wvy;
    const Real* __restrict ms = in.m;
    const Real* __restrict prs = in.pr;
    const Real* __restrict irs = in.ir;
    const Real* __restrict muIrs = in.muIr;
    const Real* __restrict mus = in.mu;
    const std::int32_t* __restrict phases = in.phase;
    Real* const drhoOut = in.drho;
    Real* const axOut = in.ax;
    Real* const ayOut = in.ay;
    const __m512d one = _mm512_set1_pd(1.0), two = _mm512_set1_pd(2.0);
    const __m512d rc2 = _mm512_set1_pd(in.rc2), eta2 = _mm512_set1_pd(in.eta2), invH = _mm512_set1_pd(in.invH),
                  fInA = _mm512_set1_pd(in.fInA), fOut = _mm512_set1_pd(in.fOut),
                  lx = _mm512_set1_pd(in.lx), invLx = _mm512_set1_pd(in.invLx), zero = _mm512_setzero_pd(),
                  fInBr = _mm512_set1_pd(in.fInB * in.invH), hh = _mm512_set1_pd(1.0 / in.invH),
                  mui = _mm512_set1_pd(run.mu), muMat = _mm512_set1_pd(run.muMaterial);
    __m512d tabD = zero, tabDj = zero, tabR = zero;
    if constexpr (Rep) {
        const RepRow& rr = *run.rep;
        tabD = _mm512_setr_pd(rr.D[0], rr.D[1], rr.D[2], rr.D[3], 0, 0, 0, 0);
        tabDj = _mm512_setr_pd(rr.Dj[0], rr.Dj[1], rr.Dj[2], rr.Dj[3], 0, 0, 0, 0);
        tabR = _mm512_setr_pd(rr.r0sq[0], rr.r0sq[1], rr.r0sq[2], rr.r0sq[3], 0, 0, 0, 0);
    }
    const __m512i wallPhase = _mm512_set1_epi64(kWall);
    const bool iWall = run.wall;
    const neighbor::StripList::Batch* bt = run.bt;
    for (std::size_t i = run.i0; i < run.i1; ++i) {
        const __m512d xi = _mm512_set1_pd(xs[i]), yi = _mm512_set1_pd(ys[i]), vxi = _mm512_set1_pd(vxs[i]),
                      vyi = _mm512_set1_pd(vys[i]), pri = _mm512_set1_pd(prs[i]), mi = _mm512_set1_pd(ms[i]);
        __m512d vvxi = zero, vvyi = zero, iri = zero, twoMuIri = zero;
        if constexpr (Walls) {
            vvxi = _mm512_set1_pd(iWall ? wvxs[i] : vxs[i]);
            vvyi = _mm512_set1_pd(iWall ? wvys[i] : vys[i]);
        }
        if constexpr (Uniform) twoMuIri = _mm512_set1_pd(2.0 * run.mu * irs[i]);
        else iri = _mm512_set1_pd(irs[i]);
        const neighbor::StripList::Batch* const btEnd = bt + (run.batchStart[i + 1] - run.batchStart[i]);
        __m512d sr = zero, sx = zero, sy = zero;
        for (; bt != btEnd; ++bt) {
            const neighbor::BatchLanes bl(*bt);
            const __mmask8 lanes = bl.mask();
            auto ld = [&bl](const Real* p) { return bl.load(p); };
            __m512d dx = _mm512_sub_pd(xi, ld(xs));
            if constexpr (Wrap)
                dx = _mm512_fnmadd_pd(
                    lx, _mm512_roundscale_pd(_mm512_mul_pd(dx, invLx), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC),
                    dx);
            const __m512d dy = _mm512_sub_pd(yi, ld(ys));
            const __m512d r2raw = _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy));
            __mmask8 near = _mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(lanes, r2raw, rc2, _CMP_LT_OQ), r2raw,
                                                    zero, _CMP_GT_OQ);
            if (near == 0) continue;
            __m512i ph = _mm512_setzero_si512();
            __mmask8 store = near;  // lanes whose j receives its share (not walls)
            if constexpr (Rep || Walls)
                ph = bl.loadPhase(phases);
            if constexpr (Walls) {
                store = _mm512_mask_cmpneq_epi64_mask(near, ph, wallPhase);
                if (iWall) near = store;
                if (near == 0) continue;
            }
            // Lanes off `near` compute garbage (even 1/0) that no sum or store ever takes.
            const __m512d r2 = r2raw;
            const __m512d ir = neighbor::rsqrtRefined(r2);  // 1/r
            // F = fInA + fInB r/h for r < h, fOut (2 - r/h)^2 / r beyond.
            const __m512d r = _mm512_mul_pd(r2, ir);
            const __m512d t = _mm512_fnmadd_pd(r, invH, two);
            const __m512d F = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(r, hh, _CMP_LT_OQ),
                                                   _mm512_mul_pd(_mm512_mul_pd(fOut, ir), _mm512_mul_pd(t, t)),
                                                   _mm512_fmadd_pd(fInBr, r, fInA));
            // Uniform: m_i F, so that C, P, V and T below come out multiplied by the mass.
            const __m512d Fm = Uniform ? _mm512_mul_pd(mi, F) : F;
            const __m512d vxj = ld(vxs), vyj = ld(vys);
            const __m512d dvx = _mm512_sub_pd(vxi, vxj);
            const __m512d dvy = _mm512_sub_pd(vyi, vyj);
            const __m512d C = _mm512_mul_pd(Fm, _mm512_fmadd_pd(dvx, dx, _mm512_mul_pd(dvy, dy)));
            const __m512d P = _mm512_mul_pd(Fm, _mm512_add_pd(pri, ld(prs)));
            // 1/(r^2 + eta^2): estimate, two Newton steps z <- z + z (1 - d z).
            const __m512d d = _mm512_add_pd(r2, eta2);
            __m512d z = _mm512_rcp14_pd(d);
            z = _mm512_fmadd_pd(z, _mm512_fnmadd_pd(d, z, one), z);
            z = _mm512_fmadd_pd(z, _mm512_fnmadd_pd(d, z, one), z);
            // V = F r^2/(r^2 + eta^2) (mu_i + mu_j)/(rho_i rho_j); Uniform: 2 mu_i/rho_i x 1/rho_j.
            __m512d V;
            if constexpr (Uniform)
                V = _mm512_mul_pd(_mm512_mul_pd(Fm, r2), _mm512_mul_pd(z, _mm512_mul_pd(twoMuIri, ld(irs))));
            else {
                V = _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(F, r2), _mm512_mul_pd(z, iri)),
                                  _mm512_fmadd_pd(mui, ld(irs), ld(muIrs)));
                // Issue 14: times the interface factor s_ij = 1 - ((mu_i - mu_j)/(mu_i + mu_j))^2
                // (interfaceViscosityFactor; 1 where both are 0).
                const __m512d muj = ld(mus), sum = _mm512_add_pd(muMat, muj);
                const __m512d dmu = _mm512_maskz_div_pd(_mm512_cmp_pd_mask(sum, zero, _CMP_GT_OQ),
                                                        _mm512_sub_pd(muMat, muj), sum);
                V = _mm512_mul_pd(V, _mm512_fnmadd_pd(dmu, dmu, one));
            }
            __m512d wdvx = dvx, wdvy = dvy;
            if constexpr (Walls) {
                // Wall lanes take the wall's extrapolated velocity in the viscous term.
                const auto wallLanes = static_cast<__mmask8>(near & ~store);
                wdvx = _mm512_sub_pd(vvxi, bl.load(wvxs, wallLanes, vxj));
                wdvy = _mm512_sub_pd(vvyi, bl.load(wvys, wallLanes, vyj));
            }
            const __m512d tx = _mm512_fnmadd_pd(P, dx, _mm512_mul_pd(V, wdvx));
            const __m512d ty = _mm512_fnmadd_pd(P, dy, _mm512_mul_pd(V, wdvy));
            // i's share m_j T, j's share m_i T (the same when Uniform: T already holds m).
            const __m512d mj = Uniform ? mi : ld(ms);
            __m512d six = Uniform ? tx : _mm512_mul_pd(mj, tx), siy = Uniform ? ty : _mm512_mul_pd(mj, ty);
            __m512d sjx = Uniform ? tx : _mm512_mul_pd(mi, tx), sjy = Uniform ? ty : _mm512_mul_pd(mi, ty);
            if constexpr (Rep) {
                const __m512d r0sq = _mm512_permutexvar_pd(ph, tabR);
                const __mmask8 close = _mm512_mask_cmp_pd_mask(near, r2, r0sq, _CMP_LT_OQ);
                if (close != 0) {
                    const __m512d ir2 = _mm512_mul_pd(ir, ir);
                    const __m512d s2 = _mm512_mul_pd(r0sq, ir2);
                    const __m512d s4 = _mm512_mul_pd(s2, s2);
                    const __m512d g = _mm512_mul_pd(_mm512_fmsub_pd(_mm512_mul_pd(s4, s4), s4, s4), ir2);
                    const __m512d gi = _mm512_mul_pd(_mm512_permutexvar_pd(ph, tabD), g);
                    const __m512d gj = _mm512_mul_pd(_mm512_permutexvar_pd(ph, tabDj), g);
                    six = _mm512_mask3_fmadd_pd(gi, dx, six, close);
                    siy = _mm512_mask3_fmadd_pd(gi, dy, siy, close);
                    sjx = _mm512_mask3_fmadd_pd(gj, dx, sjx, close);
                    sjy = _mm512_mask3_fmadd_pd(gj, dy, sjy, close);
                }
            }
            const __m512d mC = Uniform ? C : _mm512_mul_pd(mi, C);  // j's share; i's too when Uniform
            sr = Uniform ? _mm512_mask_add_pd(sr, near, sr, mC) : _mm512_mask3_fmadd_pd(mj, C, sr, near);
            sx = _mm512_mask_add_pd(sx, near, sx, six);
            sy = _mm512_mask_add_pd(sy, near, sy, siy);
            // j's share: drho_j += m_i C, a_j -= m_i T + g_ji r_ij.
            auto addTo = [&](Real* p, __m512d c) { bl.store(p, _mm512_add_pd(bl.load(p, store), c), store); };
            auto subFrom = [&](Real* p, __m512d c) { bl.store(p, _mm512_sub_pd(bl.load(p, store), c), store); };
            addTo(drhoOut, mC);
            subFrom(axOut, sjx);
            subFrom(ayOut, sjy);
        }
        // i's own sums join the shares it has had so far (walls keep their zero rates).
        if (!iWall) {
            drhoOut[i] += _mm512_reduce_add_pd(sr);
            axOut[i] += _mm512_reduce_add_pd(sx);
            ayOut[i] += _mm512_reduce_add_pd(sy);
        }
    }
}

/// The compiled variants, indexed by a particle's flags (FluidForces::kWrap | kRep | kWalls |
/// kUniform); Uniform is only ever set without Rep and Walls.
using PairKernel = void (*)(const PairInputs&, const PairRun&);
template <std::size_t F>
constexpr PairKernel variant() {
    constexpr bool wrap = F & 1, rep = F & 2, walls = F & 4;
    return &pairHalfAvx512<wrap, rep, walls, (F & 8) != 0 && !rep && !walls>;
}
template <std::size_t... F>
constexpr std::array<PairKernel, sizeof...(F)> variantTable(std::index_sequence<F...>) {
    return {variant<F>()...};
}
constexpr auto kAvx512Variants = variantTable(std::make_index_sequence<16>{});
#endif

}  // namespace

FluidForces::FluidForces(FluidParams params) : params_(params), kernel_(params.h) {
    // The pair loop takes one cut-off per phase pair for both directions.
    for (std::size_t a = 0; a < kPhaseCount; ++a)
        for (std::size_t b = 0; b < kPhaseCount; ++b)
            if (params_.repulsion[a][b].strength > 0 && params_.repulsion[b][a].strength > 0)
                RBCSPH_CHECK_EQ(params_.repulsion[a][b].r0, params_.repulsion[b][a].r0);
}

void FluidForces::computePressure(ParticleSet& ps) const {
    const std::size_t n = ps.size();
    const Eos eos = params_.eos;
    const Real* __restrict rho = ps.rho.data();
    const Real* __restrict rho0 = ps.rho0.data();
    const std::int32_t* __restrict phase = ps.phase.data();
    Real* __restrict p = ps.p.data();
#pragma omp parallel for simd schedule(static) firstprivate(eos) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const Real pi = eos.pressure(rho[i], rho0[i]);
        p[i] = phase[i] == kWall ? p[i] : pi;
    }
}

void FluidForces::computeRates(ParticleSet& ps, const neighbor::CellList& cells) {
    RBCSPH_CHECK_GE(cells.cutoff(), kernel_.support() * (1.0 - 1e-12));
    const std::size_t n = ps.size();
    pOverRho2_.resize(n);
    invRho_.resize(n);
    // Once per particle: p/rho^2, 1/rho (STYLE: EOS and 1/rho once per particle).
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const Real ir = 1.0 / ps.rho[i];
        invRho_[i] = ir;
        pOverRho2_[i] = ps.p[i] * ir * ir;
    }
    const Real* mu = ps.mu.data();
    const Real viscous = params_.viscousTerm ? 1.0 : 0.0;  // issue 14: off when an implicit step takes it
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
        const Real pri = pOverRho2_[i], iri = invRho_[i], mui = mu[i];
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
            const Real visc = mj * (mui + mu[j]) * F * r2 * iri * invRho_[j] / (r2 + eta2) *
                              interfaceViscosityFactor(mui, mu[j]) * viscous;  // issue 14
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

void FluidForces::refreshListCache(const ParticleSet& ps, const neighbor::StripList& list) {
    const std::size_t n = ps.size();
    pairFlags_.assign(n, 0);
    const auto& rep = params_.repulsion;
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const auto a = static_cast<std::size_t>(ps.phase[i]);
        std::uint8_t f = list.nearEdge(i) ? kWrap : 0;
        if (ps.phase[i] == kWall) f |= kWalls;
        bool uniform = true;
        const auto* bt = list.batches(i);
        for (std::uint32_t k = 0; k < list.batchCount(i); ++k)
            for (std::uint32_t lane = 0; lane < 8; ++lane) {
                if (!(bt[k].mask() >> lane & 1u)) continue;
                const std::uint32_t j = bt[k].index(lane);
                const auto b = static_cast<std::size_t>(ps.phase[j]);
                if (ps.phase[j] == kWall) f |= kWalls;
                if (rep[a][b].strength > 0 || rep[b][a].strength > 0) f |= kRep;
                uniform = uniform && ps.mass[j] == ps.mass[i] && ps.mu[j] == ps.mu[i];
            }
        if (uniform && !(f & (kRep | kWalls))) f |= kUniform;
        pairFlags_[i] = f;
    }
    blockWork_.resize(list.blockCount());
    for (std::size_t b = 0; b < blockWork_.size(); ++b)
        blockWork_[b] = list.batchIndex(list.blockBegin(b + 1)) - list.batchIndex(list.blockBegin(b)) + 1;
    flagsGeneration_ = list.generation();
}

void FluidForces::computeRates(ParticleSet& ps, const neighbor::StripList& list,
                               const std::array<Vec2, kPhaseCount>& bodyForce) {
    RBCSPH_CHECK_GE(list.cutoff(), kernel_.support() * (1.0 - 1e-12));
    RBCSPH_CHECK_EQ(list.size(), ps.size());
    const std::size_t n = ps.size();
    if (flagsGeneration_ != list.generation() || pairFlags_.size() != n) refreshListCache(ps, list);
    for (auto* v : {&pOverRho2_, &invRho_, &muIr_}) v->resize(n);
    // Once per particle: p/rho^2, 1/rho, mu/rho, so the loop holds no divisions; the rates
    // start from the body force.
    {
        // Raw, unaliased pointers so that the loop vectorises.
        const Real* __restrict rho = ps.rho.data();
        const Real* __restrict p = ps.p.data();
        const Real* __restrict mu = ps.mu.data();
        const std::int32_t* __restrict phase = ps.phase.data();
        Real* __restrict oIr = invRho_.data();
        Real* __restrict oPr = pOverRho2_.data();
        Real* __restrict oMuIr = muIr_.data();
        Real* __restrict drho = ps.drho.data();
        Real* __restrict ax = ps.ax.data();
        Real* __restrict ay = ps.ay.data();
        const Real viscous = params_.viscousTerm ? 1.0 : 0.0;  // issue 14: off when an implicit step takes it
        std::array<Real, kPhaseCount> gx{}, gy{};
        for (std::size_t a = 0; a < kPhaseCount; ++a)
            if (static_cast<std::int32_t>(a) != kWall) { gx[a] = bodyForce[a].x; gy[a] = bodyForce[a].y; }
#pragma omp parallel for simd schedule(static) firstprivate(gx, gy) if (n >= kParallelMinParticles)
        for (std::size_t i = 0; i < n; ++i) {
            const Real ir = 1.0 / rho[i];
            oIr[i] = ir;
            oPr[i] = p[i] * ir * ir;
            oMuIr[i] = mu[i] * ir * viscous;
            drho[i] = 0;
            ax[i] = byPhase(gx, phase[i]);
            ay[i] = byPhase(gy, phase[i]);
        }
    }
    const CubicSpline2D& k = kernel_;
    const PairInputs in{ps.x.data(), ps.y.data(), ps.vx.data(), ps.vy.data(), ps.wvx.data(), ps.wvy.data(),
                        ps.mass.data(), pOverRho2_.data(), invRho_.data(), muIr_.data(), ps.mu.data(), ps.phase.data(),
                        ps.drho.data(), ps.ax.data(), ps.ay.data(),
                        list.cutoff() < k.support() ? list.cutoff() * list.cutoff() : k.support() * k.support(),
                        params_.etaFactor * params_.h * params_.h, k.invH, -3.0 * k.sigma * k.invH * k.invH,
                        2.25 * k.sigma * k.invH * k.invH, -0.75 * k.sigma * k.invH, list.box().lx(),
                        1.0 / list.box().lx()};
    const auto& rep = params_.repulsion;
    [[maybe_unused]] const bool scalar = scalarPairLoop_;
    std::array<RepRow, kPhaseCount> repRows;
    for (std::size_t a = 0; a < kPhaseCount; ++a)
        for (std::size_t b = 0; b < kPhaseCount; ++b) {
            repRows[a].D[b] = rep[a][b].strength;
            repRows[a].Dj[b] = rep[b][a].strength;
            const Real r0 = rep[a][b].strength > 0 ? rep[a][b].r0 : rep[b][a].r0;
            repRows[a].r0sq[b] = r0 * r0;
        }
    // Particles [i0, i1) of one block: runs of one phase and one variant go to one call of the
    // vector loop; the scalar loop takes them one by one.
    const std::int32_t* phase = ps.phase.data();
    const Real viscousOn = params_.viscousTerm ? 1.0 : 0.0;  // issue 14
    auto block = [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1;) {
            const std::uint8_t f = pairFlags_[i];
            std::size_t e = i + 1;
            while (e < i1 && pairFlags_[e] == f && phase[e] == phase[i] && ps.mu[e] == ps.mu[i]) ++e;
            const auto a = static_cast<std::size_t>(phase[i]);
            const bool wall = phase[i] == kWall;
#if defined(__AVX512F__)
            static_assert(kWrap == 1 && kRep == 2 && kWalls == 4 && kUniform == 8, "kAvx512Variants' index");
            if (!scalar) {
                const PairRun run{i, e, list.batches(i), list.batchStarts(), &repRows[a], ps.mu[i] * viscousOn, ps.mu[i],
                                  wall};
                kAvx512Variants[f](in, run);
                i = e;
                continue;
            }
#endif
            for (; i < e; ++i) {
                const PairI pi{ps.x[i], ps.y[i], ps.vx[i], ps.vy[i], wall ? ps.wvx[i] : ps.vx[i],
                               wall ? ps.wvy[i] : ps.vy[i], ps.mass[i], pOverRho2_[i],
                               invRho_[i], ps.mu[i] * viscousOn, ps.mu[i], wall, &repRows[a]};
                Real drho = 0, ax = 0, ay = 0;
                if (f & kWrap) pairHalfScalar<true>(in, pi, list.batches(i), list.batchCount(i), drho, ax, ay);
                else pairHalfScalar<false>(in, pi, list.batches(i), list.batchCount(i), drho, ax, ay);
                if (!wall) {
                    ps.drho[i] += drho;
                    ps.ax[i] += ax;
                    ps.ay[i] += ay;
                }
            }
        }
    };
    // Blocks of strips: even ones at the same time (each writes only itself and the next
    // block), then odd ones; inside a block, particles in index order. The order every sum
    // is made in is fixed by the list alone, not by the threads.
    const std::size_t blocks = list.blockCount();
    // Each thread takes a contiguous share of a colour's blocks of about equal work (batches),
    // not of equal count: wall blocks have little. Which thread runs a block does not change
    // any sum.
    const std::vector<std::size_t>& work = blockWork_;
#pragma omp parallel if (n >= kParallelMinParticles)
    {
        std::size_t t = 0, nt = 1;
#if defined(_OPENMP)
        t = static_cast<std::size_t>(omp_get_thread_num());
        nt = static_cast<std::size_t>(omp_get_num_threads());
#endif
        for (std::size_t colour = 0; colour < 2; ++colour) {
            std::size_t total = 0;
            for (std::size_t b = colour; b < blocks; b += 2) total += work[b];
            std::size_t before = 0;
            for (std::size_t b = colour; b < blocks; b += 2) {
                // The block goes to the thread whose share holds the middle of its work.
                const std::size_t owner = (2 * before + work[b]) * nt / (2 * total);
                before += work[b];
                if (owner != t) continue;
                block(list.blockBegin(b), list.blockBegin(b + 1));
            }
#pragma omp barrier
        }
    }
}

}  // namespace rbcsph::sph
