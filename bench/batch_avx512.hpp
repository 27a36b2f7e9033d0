#pragma once
/// \file AVX-512 access to the lanes of a StripList::Batch, for the measured prototypes of
/// bench/ (bench_mixed_precision.cpp, bench_pair_tiles.cpp; compiled with AVX-512 flags, see
/// bench/CMakeLists.txt): each array is read with two masked loads (the lanes of the first run,
/// then those of the second) and written back with two masked stores; and 1/sqrt to round-off.
/// The program's own kernels reach a batch's lanes through neighbor/batch_lanes-inl.hpp
/// (Highway, every target); this is the hand-written AVX-512 form they replaced.
#if defined(__AVX512F__)
#include <immintrin.h>

#include <cstdint>

#include "core/types.hpp"
#include "neighbor/strip_list.hpp"

namespace rbcsph::neighbor {

struct BatchLanes {
    std::uint32_t lo;
    std::int32_t hiBase;
    __mmask8 loMask, hiMask;

    explicit BatchLanes(const StripList::Batch& b) noexcept
        : lo(b.lo), hiBase(b.hiBase), loMask(b.loMask), hiMask(b.hiMask) {}
    __mmask8 mask() const noexcept { return static_cast<__mmask8>(loMask | hiMask); }

    /// p + hiBase, formed as an integer: hiBase may lie a few below 0 (only set lanes, at
    /// hiBase + lane >= lo + popcount(loMask), are ever touched).
    template <class T>
    T* hi(T* p) const noexcept {
        return reinterpret_cast<T*>(reinterpret_cast<std::intptr_t>(p) +
                                    static_cast<std::intptr_t>(hiBase) * static_cast<std::intptr_t>(sizeof(T)));
    }
    /// Lane k = p[index(k)] for the lanes in `m` (a subset of mask()), 0 elsewhere.
    __m512d load(const Real* p, __mmask8 m) const noexcept {
        return _mm512_mask_loadu_pd(_mm512_maskz_loadu_pd(static_cast<__mmask8>(m & loMask), p + lo),
                                    static_cast<__mmask8>(m & hiMask), hi(p));
    }
    __m512d load(const Real* p) const noexcept { return load(p, mask()); }
    /// The same for the lanes in `m`, src elsewhere.
    __m512d load(const Real* p, __mmask8 m, __m512d src) const noexcept {
        return _mm512_mask_loadu_pd(_mm512_mask_loadu_pd(src, static_cast<__mmask8>(m & loMask), p + lo),
                                    static_cast<__mmask8>(m & hiMask), hi(p));
    }
    /// The phases of the lanes, widened to 64 bits (for permutes of per-phase tables).
    __m512i loadPhase(const std::int32_t* p) const noexcept {
        return _mm512_cvtepi32_epi64(_mm256_mask_loadu_epi32(_mm256_maskz_loadu_epi32(loMask, p + lo), hiMask, hi(p)));
    }
    /// p[index(k)] = v lane k, for the lanes in `m`.
    void store(Real* p, __m512d v, __mmask8 m) const noexcept {
        _mm512_mask_storeu_pd(p + lo, static_cast<__mmask8>(m & loMask), v);
        _mm512_mask_storeu_pd(hi(p), static_cast<__mmask8>(m & hiMask), v);
    }
};

/// 1/sqrt(r2): the 14-bit hardware estimate and two Newton steps y <- y (3/2 - r2/2 y^2)
/// (relative error ~1e-16, i.e. round-off).
inline __m512d rsqrtRefined(__m512d r2) noexcept {
    const __m512d hr2 = _mm512_mul_pd(_mm512_set1_pd(0.5), r2), threeHalves = _mm512_set1_pd(1.5);
    __m512d y = _mm512_rsqrt14_pd(r2);
    y = _mm512_mul_pd(y, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(y, y), threeHalves));
    return _mm512_mul_pd(y, _mm512_fnmadd_pd(hr2, _mm512_mul_pd(y, y), threeHalves));
}

}  // namespace rbcsph::neighbor
#endif
