#include "boundary/wall_adami2012.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
// GCC 12 warns inside its own AVX-512 headers (_mm512_undefined_pd; GCC bug 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

namespace rbcsph::boundary {

namespace {
/// p, rho and the extrapolated velocity of wall w from its sums (see the header).
void setWallState(ParticleSet& ps, std::size_t w, Real sw, Real svx, Real svy, Real sp, const sph::Eos& eos,
                  Real rho0w) {
    if (sw > 0) {
        const Real pw = sp / sw;
        ps.p[w] = pw;
        ps.rho[w] = eos.density(pw, rho0w);
        ps.wvx[w] = 2.0 * ps.vx[w] - svx / sw;
        ps.wvy[w] = 2.0 * ps.vy[w] - svy / sw;
    } else {
        ps.p[w] = eos.background;
        ps.rho[w] = rho0w;
        ps.wvx[w] = ps.vx[w];
        ps.wvy[w] = ps.vy[w];
    }
}

/// Shared by both neighbour structures: the wall loop over `Neighbours::forEachNeighbor`.
template <class Neighbours>
void updateWalls(ParticleSet& ps, const Neighbours& cells, const sph::FluidForces& fluid,
                 const std::array<Vec2, kPhaseCount>& bodyForce);
}  // namespace

void updateWallsAdami2012(ParticleSet& ps, const neighbor::CellList& cells, const sph::FluidForces& fluid,
                          const std::array<Vec2, kPhaseCount>& bodyForce) {
    updateWalls(ps, cells, fluid, bodyForce);
}

#if defined(__AVX512F__)
namespace {
/// The four sums of one wall particle over its candidate ranges, 8 lanes at a time:
/// sum W, sum v_f W (x, y), sum (p_f + rho_f g_f . r_wf) W over fluid f within the support.
template <bool Wrap>
void wallSumsAvx512(const ParticleSet& ps, const neighbor::StripList& list, std::size_t w, const sph::CubicSpline2D& k,
                    const __m512d gxTab, const __m512d gyTab, Real& sw, Real& svx, Real& svy, Real& sp) {
    const Real rc = list.cutoff() < k.support() ? list.cutoff() : k.support();
    const __m512d xw = _mm512_set1_pd(ps.x[w]), yw = _mm512_set1_pd(ps.y[w]), rc2 = _mm512_set1_pd(rc * rc),
                  invH = _mm512_set1_pd(k.invH), sigma = _mm512_set1_pd(k.sigma), one = _mm512_set1_pd(1.0),
                  two = _mm512_set1_pd(2.0), half = _mm512_set1_pd(0.5), threeHalves = _mm512_set1_pd(1.5),
                  c075 = _mm512_set1_pd(0.75), c025 = _mm512_set1_pd(0.25), zero = _mm512_setzero_pd(),
                  lx = _mm512_set1_pd(list.box().lx()), invLx = _mm512_set1_pd(1.0 / list.box().lx());
    const __m512i wallPhase = _mm512_set1_epi64(static_cast<std::int32_t>(Phase::Wall));
    __m512d aw = zero, avx = zero, avy = zero, ap = zero;
    const auto* rg = list.ranges(w);
    for (std::uint32_t r = 0; r < list.rangeCount(w); ++r)
        for (std::uint32_t j = rg[r].begin; j < rg[r].end; j += 8) {
            const std::uint32_t left = rg[r].end - j;
            const auto lanes = left >= 8 ? static_cast<__mmask8>(0xFF) : static_cast<__mmask8>((1u << left) - 1u);
            __m512d dx = _mm512_sub_pd(xw, _mm512_maskz_loadu_pd(lanes, ps.x.data() + j));
            if constexpr (Wrap)
                dx = _mm512_fnmadd_pd(
                    lx, _mm512_roundscale_pd(_mm512_mul_pd(dx, invLx), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC), dx);
            const __m512d dy = _mm512_sub_pd(yw, _mm512_maskz_loadu_pd(lanes, ps.y.data() + j));
            const __m512d r2raw = _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy));
            const __m512i ph = _mm512_cvtepi32_epi64(_mm256_maskz_loadu_epi32(lanes, ps.phase.data() + j));
            const __mmask8 near = _mm512_mask_cmpneq_epi64_mask(
                _mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(lanes, r2raw, rc2, _CMP_LT_OQ), r2raw, zero, _CMP_GT_OQ),
                ph, wallPhase);
            if (near == 0) continue;
            const __m512d r2 = _mm512_mask_blend_pd(near, one, r2raw);
            __m512d ir = _mm512_rsqrt14_pd(r2);
            const __m512d hr2 = _mm512_mul_pd(half, r2);
            ir = _mm512_mul_pd(ir, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(ir, ir), threeHalves));
            ir = _mm512_mul_pd(ir, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(ir, ir), threeHalves));
            const __m512d q = _mm512_mul_pd(_mm512_mul_pd(r2, ir), invH);
            const __m512d t = _mm512_sub_pd(two, q);
            // W = sigma (1 - 1.5 q^2 + 0.75 q^3) for q < 1, sigma 0.25 (2 - q)^3 beyond.
            const __m512d q2 = _mm512_mul_pd(q, q);
            const __m512d inner = _mm512_fmadd_pd(q2, _mm512_fmsub_pd(c075, q, threeHalves), one);
            const __m512d outer = _mm512_mul_pd(c025, _mm512_mul_pd(t, _mm512_mul_pd(t, t)));
            const __m512d W = _mm512_mul_pd(sigma, _mm512_mask_blend_pd(_mm512_cmp_pd_mask(q, one, _CMP_LT_OQ), outer, inner));
            const __m512d gx = _mm512_permutexvar_pd(ph, gxTab), gy = _mm512_permutexvar_pd(ph, gyTab);
            const __m512d pg = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(near, ps.rho.data() + j),
                                               _mm512_fmadd_pd(gx, dx, _mm512_mul_pd(gy, dy)),
                                               _mm512_maskz_loadu_pd(near, ps.p.data() + j));
            aw = _mm512_mask_add_pd(aw, near, aw, W);
            avx = _mm512_mask3_fmadd_pd(_mm512_maskz_loadu_pd(near, ps.vx.data() + j), W, avx, near);
            avy = _mm512_mask3_fmadd_pd(_mm512_maskz_loadu_pd(near, ps.vy.data() + j), W, avy, near);
            ap = _mm512_mask3_fmadd_pd(pg, W, ap, near);
        }
    sw = _mm512_reduce_add_pd(aw);
    svx = _mm512_reduce_add_pd(avx);
    svy = _mm512_reduce_add_pd(avy);
    sp = _mm512_reduce_add_pd(ap);
}
}  // namespace
#endif

void updateWallsAdami2012(ParticleSet& ps, const neighbor::StripList& list, const sph::FluidForces& fluid,
                          const std::array<Vec2, kPhaseCount>& bodyForce) {
#if defined(__AVX512F__)
    const std::size_t n = ps.size();
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    const auto& kern = fluid.kernel();
    const auto& eos = fluid.params().eos;
    const Real rho0w = fluid.params().phases.rho0[static_cast<std::size_t>(Phase::Wall)];
    const __m512d gxTab = _mm512_setr_pd(bodyForce[0].x, bodyForce[1].x, bodyForce[2].x, bodyForce[3].x, 0, 0, 0, 0);
    const __m512d gyTab = _mm512_setr_pd(bodyForce[0].y, bodyForce[1].y, bodyForce[2].y, bodyForce[3].y, 0, 0, 0, 0);
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t w = 0; w < n; ++w) {
        if (ps.phase[w] != wall) continue;
        Real sw = 0, svx = 0, svy = 0, sp = 0;
        if (list.nearEdge(w)) wallSumsAvx512<true>(ps, list, w, kern, gxTab, gyTab, sw, svx, svy, sp);
        else wallSumsAvx512<false>(ps, list, w, kern, gxTab, gyTab, sw, svx, svy, sp);
        setWallState(ps, w, sw, svx, svy, sp, eos, rho0w);
    }
#else
    updateWalls(ps, list, fluid, bodyForce);
#endif
}

namespace {
template <class Neighbours>
void updateWalls(ParticleSet& ps, const Neighbours& cells, const sph::FluidForces& fluid,
                 const std::array<Vec2, kPhaseCount>& bodyForce) {
    const std::size_t n = ps.size();
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    const auto& kern = fluid.kernel();
    const auto& eos = fluid.params().eos;
    const Real rho0w = fluid.params().phases.rho0[static_cast<std::size_t>(Phase::Wall)];
    const Real* x = ps.x.data();
    const Real* y = ps.y.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t w = 0; w < n; ++w) {
        if (ps.phase[w] != wall) continue;
        Real sw = 0, svx = 0, svy = 0, sp = 0;
        cells.forEachNeighbor(w, x, y, [&](std::uint32_t f, Real dx, Real dy, Real r2) {
            if (ps.phase[f] == wall) return;
            const Real W = kern.value(std::sqrt(r2));
            const Vec2 g = bodyForce[static_cast<std::size_t>(ps.phase[f])];
            sw += W;
            svx += ps.vx[f] * W;
            svy += ps.vy[f] * W;
            sp += (ps.p[f] + ps.rho[f] * (g.x * dx + g.y * dy)) * W;  // (dx, dy) = r_w - r_f
        });
        setWallState(ps, w, sw, svx, svy, sp, eos, rho0w);
    }
}

}  // namespace

}  // namespace rbcsph::boundary
