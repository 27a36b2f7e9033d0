// Per-target include guard (Highway's convention; see neighbor/batch_lanes-inl.hpp).
#if defined(RBCSPH_SIMD_MATH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RBCSPH_SIMD_MATH_INL_H_
#undef RBCSPH_SIMD_MATH_INL_H_
#else
#define RBCSPH_SIMD_MATH_INL_H_
#endif
/// \file Vector building blocks of the kernels, to round-off on every target: a distance r and
/// the reciprocals 1/r and 1/(r^2 + eta^2) of the pair terms, and a lookup in a per-phase table.
/// How a target computes the reciprocals is decided here alone (the kernels' formulas do not
/// change), by measurement (docs/performance.md, "Fifth round"):
/// - AVX-512: its 14-bit hardware estimates refined by two Newton steps (each squares the
///   relative error: 14 -> 28 -> 56 bits), no division. On the Zen 5 development machine a
///   square root and two divisions are 10 % faster, but Intel's AVX-512 cores divide 512-bit
///   vectors 3-4 times slower; the estimates are the same speed everywhere.
/// - the others (AVX2, SSE4, NEON, the portable fallback): a square root and two divisions,
///   exact to half an ulp each; on the development machine 25 % faster for AVX2 than float
///   estimates refined in double (1,296 against ~1,800 us for the 20k pair loop).
#include <hwy/highway.h>

#include <array>
#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace rbcsph::simd::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// r, 1/r and 1/(r^2 + eta2) of lanes with squared distances r2 > 0.
template <class D>
struct DistanceTerms {
    hn::Vec<D> r, ir, z;
};

#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
/// 1/sqrt(x) to round-off: y <- y (3/2 - x/2 y^2) from the 14-bit estimate.
template <class D>
hn::Vec<D> reciprocalSqrt(D d, hn::Vec<D> x) {
    static_assert(hn::MaxLanes(D()) == 8, "full AVX-512 vectors of doubles");
    const auto hx = hn::Mul(hn::Set(d, 0.5), x), threeHalves = hn::Set(d, 1.5);
    auto y = hn::Vec<D>{_mm512_rsqrt14_pd(x.raw)};
    y = hn::Mul(y, hn::NegMulAdd(hx, hn::Mul(y, y), threeHalves));
    return hn::Mul(y, hn::NegMulAdd(hx, hn::Mul(y, y), threeHalves));
}
/// 1/x to round-off: z <- z + z (1 - x z) from the 14-bit estimate.
template <class D>
hn::Vec<D> reciprocal(D d, hn::Vec<D> x) {
    const auto one = hn::Set(d, 1.0);
    auto z = hn::Vec<D>{_mm512_rcp14_pd(x.raw)};
    z = hn::MulAdd(z, hn::NegMulAdd(x, z, one), z);
    return hn::MulAdd(z, hn::NegMulAdd(x, z, one), z);
}
template <class D>
DistanceTerms<D> distanceTerms(D d, hn::Vec<D> r2, hn::Vec<D> eta2) {
    const auto ir = reciprocalSqrt(d, r2);
    return {hn::Mul(r2, ir), ir, reciprocal(d, hn::Add(r2, eta2))};
}
/// r from r2.
template <class D>
hn::Vec<D> distance(D d, hn::Vec<D> r2) {
    return hn::Mul(r2, reciprocalSqrt(d, r2));
}
#else
template <class D>
DistanceTerms<D> distanceTerms(D d, hn::Vec<D> r2, hn::Vec<D> eta2) {
    const auto one = hn::Set(d, 1.0), r = hn::Sqrt(r2);
    return {r, hn::Div(one, r), hn::Div(one, hn::Add(r2, eta2))};
}
template <class D>
hn::Vec<D> distance(D, hn::Vec<D> r2) {
    return hn::Sqrt(r2);
}
#endif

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
