// Per-target include guard (Highway's convention; see neighbor/batch_lanes-inl.hpp).
#if defined(RBCSPH_SIMD_MATH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RBCSPH_SIMD_MATH_INL_H_
#undef RBCSPH_SIMD_MATH_INL_H_
#else
#define RBCSPH_SIMD_MATH_INL_H_
#endif
/// \file Vector building blocks of the kernels, to round-off on every target: 1/sqrt(x) and
/// 1/x without a division where the target has a fast estimate (an estimate refined by Newton
/// steps: each step squares the relative error), and a lookup in a per-phase table. Which
/// estimate a target uses is decided here alone; the kernels' formulas do not change.
#include <hwy/highway.h>

#include <array>
#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace rbcsph::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
/// AVX-512's 14-bit estimates of 1/sqrt and 1/x for doubles: two Newton steps (14 -> 28 -> 56 bits).
inline constexpr int kNewtonSteps = 2;
template <class D>
hn::Vec<D> estimateReciprocalSqrt(D, hn::Vec<D> x) {
    static_assert(hn::MaxLanes(D()) == 8, "full AVX-512 vectors of doubles");
    return hn::Vec<D>{_mm512_rsqrt14_pd(x.raw)};
}
template <class D>
hn::Vec<D> estimateReciprocal(D, hn::Vec<D> x) {
    return hn::Vec<D>{_mm512_rcp14_pd(x.raw)};
}
#define RBCSPH_SIMD_HAS_ESTIMATES 1
#elif HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_SSE4
/// x86's 12-bit estimates of 1/sqrt and 1/x for floats, on x rounded to float (the kernels'
/// arguments are squared distances and their sums, within float's range): three Newton steps
/// (12 -> 24 -> 48 -> full double precision).
inline constexpr int kNewtonSteps = 3;
template <class D>
hn::Vec<D> estimateReciprocalSqrt(D d, hn::Vec<D> x) {
    const hn::Rebind<float, D> df;
    return hn::PromoteTo(d, hn::ApproximateReciprocalSqrt(hn::DemoteTo(df, x)));
}
template <class D>
hn::Vec<D> estimateReciprocal(D d, hn::Vec<D> x) {
    const hn::Rebind<float, D> df;
    return hn::PromoteTo(d, hn::ApproximateReciprocal(hn::DemoteTo(df, x)));
}
#define RBCSPH_SIMD_HAS_ESTIMATES 1
#else
#define RBCSPH_SIMD_HAS_ESTIMATES 0
#endif

/// 1/sqrt(x) for x > 0, to round-off (relative error ~1e-16); y <- y (3/2 - x/2 y^2).
template <class D>
hn::Vec<D> reciprocalSqrt(D d, hn::Vec<D> x) {
#if RBCSPH_SIMD_HAS_ESTIMATES
    const auto hx = hn::Mul(hn::Set(d, 0.5), x), threeHalves = hn::Set(d, 1.5);
    auto y = estimateReciprocalSqrt(d, x);
    for (int k = 0; k < kNewtonSteps; ++k) y = hn::Mul(y, hn::NegMulAdd(hx, hn::Mul(y, y), threeHalves));
    return y;
#else
    return hn::Div(hn::Set(d, 1.0), hn::Sqrt(x));
#endif
}

/// 1/x for x > 0, to round-off; z <- z + z (1 - x z).
template <class D>
hn::Vec<D> reciprocal(D d, hn::Vec<D> x) {
#if RBCSPH_SIMD_HAS_ESTIMATES
    const auto one = hn::Set(d, 1.0);
    auto z = estimateReciprocal(d, x);
    for (int k = 0; k < kNewtonSteps; ++k) z = hn::MulAdd(z, hn::NegMulAdd(x, z, one), z);
    return z;
#else
    return hn::Div(hn::Set(d, 1.0), x);
#endif
}
#undef RBCSPH_SIMD_HAS_ESTIMATES

/// A table of 4 values (one per phase) looked up by a vector of phases (int64 lanes 0..3): one
/// permute where a vector holds the table, selects where it does not.
template <class D>
class PhaseTable {
public:
    using V = hn::Vec<D>;
    using DI = hn::RebindToSigned<D>;
    PhaseTable() = default;
    PhaseTable(D d, const std::array<double, 4>& t) {
        if constexpr (kPermute) {
            alignas(64) double padded[hn::MaxLanes(D())] = {};
            for (std::size_t k = 0; k < 4; ++k) padded[k] = t[k];
            table_ = hn::Load(d, padded);
        } else {
            for (std::size_t k = 0; k < 4; ++k) each_[k] = hn::Set(d, t[k]);
        }
    }
    V operator()(D d, hn::Vec<DI> phase) const {
        if constexpr (kPermute) {
            return hn::TableLookupLanes(table_, hn::IndicesFromVec(d, phase));
        } else {
            const DI di;
            V v = each_[0];
            for (std::int64_t k = 1; k < 4; ++k) v = hn::IfThenElse(hn::RebindMask(d, hn::Eq(phase, hn::Set(di, k))), each_[k], v);
            return v;
        }
    }

private:
    static constexpr bool kPermute = hn::MaxLanes(D()) >= 4;
    V table_{};
    V each_[4]{};
};

}  // namespace rbcsph::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
