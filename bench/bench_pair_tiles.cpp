/// \file Does the pair loop pay per run of candidates (its masked loads and stores) rather than
/// per pair? A measurement, not program code: a prototype of the plain pair loop (Uniform
/// variant: one mass and one viscosity, walls and the periodic seam ignored, as in
/// bench_mixed_precision.cpp) in double, 8 lanes, over "tiles" of K consecutive particles: the
/// union of the K particles' half-list runs is loaded once per batch and serves all K (their
/// pairs are told apart by the distance test, which also drops the self pair), and j's shares
/// of all K go to memory in one read-modify-write. K = 1 is the production loop's structure;
/// K = 2 has 30 % fewer batches, i.e. loads and stores, per particle for 40 % more lanes of
/// arithmetic. (K > 2 would need a mask j > i per particle: the union clipped above the
/// tile's first particle holds, for its third, the second; for K = 2 the only such j is the
/// second particle itself, which the distance test drops, r^2 = 0.) PadToMost: every tile gets
/// as many batches as the tile with the most (empty, fully masked ones appended) and no early
/// exit, so that the loop has no data-dependent branch: what an empty batch costs (its
/// arithmetic, no memory touched) against a real one (the same arithmetic and its loads and
/// stores).
/// ShareMode (K = 1): what the read-modify-write of j's shares costs, by loops that skip part
/// of it (their rates are wrong, their error counters large: timings only).
///   build/bench/bench_pair_tiles --benchmark_min_time=0.3
/// Counters: batches per tile and per particle, and the largest rate error against a scalar
/// double reference over the same pairs, relative to the largest rate.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bench_problems.hpp"
#include "boundary/wall_adami2012.hpp"
#include "neighbor/strip_list.hpp"
#include "sph/fluid_forces.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>

#include "batch_avx512.hpp"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace {
using namespace rbcsph;
using neighbor::StripList;

/// What j's shares do (ShareMode::Add alone gives the right rates; the others measure what the
/// read-modify-write of j's rates costs, their rates are wrong).
enum class ShareMode {
    Add,            ///< the production loop's: masked load, add, masked store
    StoreOnly,      ///< the masked stores without the loads
    None,           ///< no j shares at all (i's sums only)
    LoadElsewhere,  ///< the loads from other arrays than the stores (no store-to-load dependency)
    NotFirstRun,    ///< Add, but none for the first run of a particle's first batch (its own strip)
};

template <int K, bool PadToMost = false, ShareMode Shares = ShareMode::Add>
struct Tiles : bench::PreparedLammps {
    std::vector<StripList::Batch> batches;
    std::vector<std::uint32_t> start;  ///< tile t's batches [start[t], start[t + 1]); tile t = particles K t ...
    std::vector<Real> pr, ir, drho, ax, ay, rd, rx, ry;  // rd, rx, ry: LoadElsewhere's reads
    std::size_t n = 0, tiles = 0;

    explicit Tiles(long size) : bench::PreparedLammps(size) {
        const auto& ps = b.particles;
        n = ps.size();
        tiles = (n + K - 1) / K;
        start.assign(tiles + 1, 0);
        std::vector<StripList::Range> runs;
        for (std::size_t t = 0; t < tiles; ++t) {
            // The union of the tile's half-list runs (each particle's ranges clipped above it).
            runs.clear();
            const std::size_t a = K * t;
            for (std::size_t i = a; i < std::min(n, a + K); ++i)
                for (std::uint32_t k = 0; k < list.rangeCount(i); ++k) {
                    const auto r = list.ranges(i)[k];
                    const std::uint32_t b0 = std::max<std::uint32_t>(r.begin, static_cast<std::uint32_t>(a) + 1);
                    if (b0 < r.end) runs.push_back({b0, r.end});
                }
            std::sort(runs.begin(), runs.end(), [](auto u, auto v) { return u.begin < v.begin; });
            std::vector<StripList::Range> merged;
            for (const auto& r : runs)
                if (!merged.empty() && r.begin <= merged.back().end) merged.back().end = std::max(merged.back().end, r.end);
                else merged.push_back(r);
            StripList::packRuns(merged.data(), merged.size(), [&](const StripList::Batch& bt) { batches.push_back(bt); });
            start[t + 1] = static_cast<std::uint32_t>(batches.size());
        }
        if constexpr (PadToMost) {  // every tile the same number of batches (empty ones appended)
            std::uint32_t most = 0;
            for (std::size_t t = 0; t < tiles; ++t) most = std::max(most, start[t + 1] - start[t]);
            std::vector<StripList::Batch> padded;
            for (std::size_t t = 0; t < tiles; ++t) {
                padded.insert(padded.end(), batches.begin() + start[t], batches.begin() + start[t + 1]);
                padded.resize((t + 1) * most);
            }
            for (std::size_t t = 0; t <= tiles; ++t) start[t] = static_cast<std::uint32_t>(t * most);
            batches = std::move(padded);
        }
        for (auto* v : {&pr, &ir, &drho, &ax, &ay, &rd, &rx, &ry}) v->resize(n);
    }

    void rates() {
        const auto& ps = b.particles;
        for (std::size_t i = 0; i < n; ++i) {
            ir[i] = 1.0 / ps.rho[i];
            pr[i] = ps.p[i] * ir[i] * ir[i];
            drho[i] = ax[i] = ay[i] = 0;
        }
        const auto& k = fluid.kernel();
        const Real m = ps.mass[n / 2], mu = ps.mu[n / 2];
        const __m512d two = _mm512_set1_pd(2.0), one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd();
        const __m512d rc2 = _mm512_set1_pd(k.support() * k.support());
        const __m512d eta2 = _mm512_set1_pd(fluid.params().etaFactor * fluid.params().h * fluid.params().h);
        const __m512d invH = _mm512_set1_pd(k.invH), hh = _mm512_set1_pd(1.0 / k.invH);
        const __m512d fInA = _mm512_set1_pd(-3.0 * k.sigma * k.invH * k.invH);
        const __m512d fInBr = _mm512_set1_pd(2.25 * k.sigma * k.invH * k.invH * k.invH);
        const __m512d fOut = _mm512_set1_pd(-0.75 * k.sigma * k.invH);
        const __m512d mm = _mm512_set1_pd(m);
        const Real* __restrict xs = ps.x.data();
        const Real* __restrict ys = ps.y.data();
        const Real* __restrict vxs = ps.vx.data();
        const Real* __restrict vys = ps.vy.data();
        const Real* __restrict prs = pr.data();
        const Real* __restrict irs = ir.data();
        Real* const dr = drho.data();
        Real* const fx = ax.data();
        Real* const fy = ay.data();
        const StripList::Batch* bt = batches.data();
        for (std::size_t t = 0; t < tiles; ++t) {
            const std::size_t a = K * t;
            const int kk = static_cast<int>(std::min<std::size_t>(K, n - a));
            __m512d xi[K], yi[K], vxi[K], vyi[K], pri[K], twoMuIri[K], sr[K], sx[K], sy[K];
            for (int q = 0; q < K; ++q) {
                const std::size_t i = a + static_cast<std::size_t>(std::min(q, kk - 1));
                xi[q] = _mm512_set1_pd(xs[i]);
                yi[q] = _mm512_set1_pd(ys[i]);
                vxi[q] = _mm512_set1_pd(vxs[i]);
                vyi[q] = _mm512_set1_pd(vys[i]);
                pri[q] = _mm512_set1_pd(prs[i]);
                twoMuIri[q] = _mm512_set1_pd(2.0 * mu * irs[i]);
                sr[q] = sx[q] = sy[q] = zero;
            }
            for (const StripList::Batch* e = batches.data() + start[t + 1]; bt != e; ++bt) {
                const neighbor::BatchLanes bl(*bt);
                const __mmask8 lanes = bl.mask();
                const __m512d xj = bl.load(xs), yj = bl.load(ys), vxj = bl.load(vxs), vyj = bl.load(vys),
                              prj = bl.load(prs), irj = bl.load(irs);
                __m512d jr = zero, jx = zero, jy = zero;
                __mmask8 any = 0;
                for (int q = 0; q < K; ++q) {
                    if (q >= kk) break;
                    const __m512d dx = _mm512_sub_pd(xi[q], xj), dy = _mm512_sub_pd(yi[q], yj);
                    const __m512d r2 = _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy));
                    const __mmask8 near =
                        _mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(lanes, r2, rc2, _CMP_LT_OQ), r2, zero, _CMP_GT_OQ);
                    if constexpr (!PadToMost)
                        if (near == 0) continue;
                    any |= near;
                    const __m512d irr = neighbor::rsqrtRefined(r2);
                    const __m512d r = _mm512_mul_pd(r2, irr);
                    const __m512d tt = _mm512_fnmadd_pd(r, invH, two);
                    const __m512d F = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(r, hh, _CMP_LT_OQ),
                                                           _mm512_mul_pd(_mm512_mul_pd(fOut, irr), _mm512_mul_pd(tt, tt)),
                                                           _mm512_fmadd_pd(fInBr, r, fInA));
                    const __m512d Fm = _mm512_maskz_mul_pd(near, mm, F);  // 0 off `near`: shares add nothing there
                    const __m512d dvx = _mm512_sub_pd(vxi[q], vxj), dvy = _mm512_sub_pd(vyi[q], vyj);
                    const __m512d C = _mm512_mul_pd(Fm, _mm512_fmadd_pd(dvx, dx, _mm512_mul_pd(dvy, dy)));
                    const __m512d P = _mm512_mul_pd(Fm, _mm512_add_pd(pri[q], prj));
                    const __m512d d = _mm512_add_pd(r2, eta2);
                    __m512d z = _mm512_rcp14_pd(d);
                    z = _mm512_fmadd_pd(z, _mm512_fnmadd_pd(d, z, one), z);
                    z = _mm512_fmadd_pd(z, _mm512_fnmadd_pd(d, z, one), z);
                    const __m512d V = _mm512_mul_pd(_mm512_mul_pd(Fm, r2), _mm512_mul_pd(z, _mm512_mul_pd(twoMuIri[q], irj)));
                    const __m512d tx = _mm512_fnmadd_pd(P, dx, _mm512_mul_pd(V, dvx));
                    const __m512d ty = _mm512_fnmadd_pd(P, dy, _mm512_mul_pd(V, dvy));
                    // Lanes off `near` may hold NaN (r2 = 0: the self pair): masked adds only.
                    sr[q] = _mm512_mask_add_pd(sr[q], near, sr[q], C);
                    sx[q] = _mm512_mask_add_pd(sx[q], near, sx[q], tx);
                    sy[q] = _mm512_mask_add_pd(sy[q], near, sy[q], ty);
                    jr = _mm512_mask_add_pd(jr, near, jr, C);
                    jx = _mm512_mask_add_pd(jx, near, jx, tx);
                    jy = _mm512_mask_add_pd(jy, near, jy, ty);
                }
                if (any == 0) continue;
                if constexpr (Shares == ShareMode::Add) {
                    bl.store(dr, _mm512_add_pd(bl.load(dr, any), jr), any);
                    bl.store(fx, _mm512_sub_pd(bl.load(fx, any), jx), any);
                    bl.store(fy, _mm512_sub_pd(bl.load(fy, any), jy), any);
                } else if constexpr (Shares == ShareMode::StoreOnly) {
                    bl.store(dr, jr, any);
                    bl.store(fx, jx, any);
                    bl.store(fy, jy, any);
                } else if constexpr (Shares == ShareMode::NotFirstRun) {
                    const __mmask8 own = bt == batches.data() + start[t] ? static_cast<__mmask8>(any & bl.hiMask) : any;
                    bl.store(dr, _mm512_add_pd(bl.load(dr, own), jr), own);
                    bl.store(fx, _mm512_sub_pd(bl.load(fx, own), jx), own);
                    bl.store(fy, _mm512_sub_pd(bl.load(fy, own), jy), own);
                } else if constexpr (Shares == ShareMode::LoadElsewhere) {
                    bl.store(dr, _mm512_add_pd(bl.load(rd.data(), any), jr), any);
                    bl.store(fx, _mm512_sub_pd(bl.load(rx.data(), any), jx), any);
                    bl.store(fy, _mm512_sub_pd(bl.load(ry.data(), any), jy), any);
                }
            }
            for (int q = 0; q < kk; ++q) {
                const std::size_t i = a + static_cast<std::size_t>(q);
                dr[i] += _mm512_reduce_add_pd(sr[q]);
                fx[i] += _mm512_reduce_add_pd(sx[q]);
                fy[i] += _mm512_reduce_add_pd(sy[q]);
            }
        }
    }

    /// The tile loop's accuracy against the plain formula (bench::plainFormulaErrors).
    std::pair<Real, Real> error() {
        rates();
        return bench::plainFormulaErrors(b.particles, list, fluid, drho, ax, ay);
    }
};

template <int K, bool PadToMost = false, ShareMode Shares = ShareMode::Add>
void BM_PairTiles(benchmark::State& st) {
    Tiles<K, PadToMost, Shares> p(st.range(0));
    const auto [errRho, errA] = p.error();
    for (auto _ : st) p.rates();
    const auto n = static_cast<double>(p.n);
    st.SetItemsProcessed(st.iterations() * static_cast<long>(p.n));
    st.counters["batches/tile"] = static_cast<double>(p.batches.size()) / static_cast<double>(p.tiles);
    st.counters["batches/particle"] = static_cast<double>(p.batches.size()) / n;
    st.counters["err_drho"] = errRho;
    st.counters["err_a"] = errA;
}
BENCHMARK(BM_PairTiles<1>)->Apply(bench::prototypeSizes);
BENCHMARK(BM_PairTiles<2>)->Apply(bench::prototypeSizes);
BENCHMARK(BM_PairTiles<1, true>)->Apply(bench::prototypeSizes);
BENCHMARK(BM_PairTiles<1, false, ShareMode::StoreOnly>)->Apply(bench::prototypeSizes);
BENCHMARK(BM_PairTiles<1, false, ShareMode::None>)->Apply(bench::prototypeSizes);
BENCHMARK(BM_PairTiles<1, false, ShareMode::LoadElsewhere>)->Apply(bench::prototypeSizes);
BENCHMARK(BM_PairTiles<1, false, ShareMode::NotFirstRun>)->Apply(bench::prototypeSizes);

}  // namespace
#endif

BENCHMARK_MAIN();
