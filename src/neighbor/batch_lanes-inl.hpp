// Per-target include guard (Highway's convention for headers compiled once per target: this
// file is included again for each target by hwy/foreach_target.h in the kernels' files).
#if defined(RBCSPH_NEIGHBOR_BATCH_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RBCSPH_NEIGHBOR_BATCH_LANES_INL_H_
#undef RBCSPH_NEIGHBOR_BATCH_LANES_INL_H_
#else
#define RBCSPH_NEIGHBOR_BATCH_LANES_INL_H_
#endif
/// \file The lanes of a StripList::Batch as one vector of the current Highway target (the
/// loops that run over batches: sph/fluid_kernels.cpp, boundary/wall_kernels.cpp). A batch of
/// `kLayout.lanes` lanes is one vector of doubles: lane k holds index lo + k (bit k of loMask)
/// or hiBase + k (bit k of hiMask). Only this file knows how a target reads and writes them:
/// - AVX-512 and AVX2 have masked loads that touch only the lanes of the mask: two per array
///   (hiBase may lie below 0: the pointer is formed as an integer, and only lanes at or above
///   0 are ever touched); AVX-512 also stores j's shares with two masked stores;
/// - the others (SSE4, NEON, the portable fallback) read whole vectors from batches placed in
///   bounds (neighbor/batch_layout.hpp);
/// - all but AVX-512 write j's shares lane by lane, so that no lane outside the mask is ever
///   written (another thread may own it).
#include <hwy/highway.h>

#include <array>
#include <bit>
#include <cstdint>

#include "core/types.hpp"
#include "neighbor/batch_layout.hpp"
#include "neighbor/strip_list.hpp"

HWY_BEFORE_NAMESPACE();
namespace rbcsph::neighbor::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// Vectors of doubles as the kernels use them: the target's full width, at most 8 lanes (a
/// Batch's masks are 8 bits).
using DReal = hn::CappedTag<Real, 8>;
using VReal = hn::Vec<DReal>;
using MReal = hn::Mask<DReal>;
/// The phases of a batch's lanes: int32 in memory, widened to 64 bits to match the doubles.
using DPhase32 = hn::Rebind<std::int32_t, DReal>;
using DPhase = hn::Rebind<std::int64_t, DReal>;
using VPhase = hn::Vec<DPhase>;

/// Masked loads that touch only the lanes of the mask: AVX-512 and AVX2 (vmaskmovpd).
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL || HWY_TARGET == HWY_AVX2
inline constexpr bool kMaskedLoads = true;
#else
inline constexpr bool kMaskedLoads = false;
#endif
/// Masked stores for j's shares: AVX-512 alone. AVX2's vmaskmovpd stores were 3 % faster on
/// one thread (the 20k pair loop 1,271 against 1,316 us) but 5.7x slower on two (6,743
/// against 1,189 us on one; two processes each on one thread ran at full speed): on the Zen 5
/// development machine they stall when another core works nearby. AVX2 writes j's shares lane
/// by lane, as the targets without masked memory operations do.
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
inline constexpr bool kMaskedStores = true;
#else
inline constexpr bool kMaskedStores = false;
#endif
/// How this target's batches are packed.
inline constexpr BatchLayout kLayout{static_cast<std::uint32_t>(hn::MaxLanes(DReal())), !kMaskedLoads};

class BatchLanes {
public:
    explicit BatchLanes(const StripList::Batch& b) noexcept
        : lo_(b.lo), hiBase_(b.hiBase), loBits_(b.loMask), hiBits_(b.hiMask),
          loM_(maskOf(DReal(), b.loMask)), hiM_(maskOf(DReal(), b.hiMask)), m_(maskOf(DReal(), b.mask())) {}
    /// The lanes in use.
    MReal mask() const noexcept { return m_; }
    /// The lanes in use with lo < x < hi.
    MReal within(VReal x, VReal lo, VReal hi) const noexcept {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
        // Two compares under the mask, no mask arithmetic.
        if constexpr (hn::MaxLanes(DReal()) == 8)
            return MReal{_mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(m_.raw, x.raw, hi.raw, _CMP_LT_OQ), x.raw, lo.raw, _CMP_GT_OQ)};
#endif
        return hn::And(m_, hn::And(hn::Lt(x, hi), hn::Gt(x, lo)));
    }
    /// Lane k = p[index(k)] for the lanes of mask() (any finite value of p or 0 elsewhere).
    VReal load(const Real* p) const noexcept { return loadLanes(p, loM_, hiM_); }
    /// The same for the lanes in `m` (a subset of mask()), `src` elsewhere.
    VReal load(const Real* p, MReal m, VReal src) const noexcept {
        return hn::IfThenElse(m, load(p), src);
    }
    /// The phases of the lanes (0, a valid phase, off the mask).
    VPhase loadPhase(const std::int32_t* p) const noexcept {
        const DPhase32 d32;
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
        // A merging masked load for the second run, as in loadLanes.
        if constexpr (hn::MaxLanes(DReal()) == 8)
            return hn::PromoteTo(DPhase(), hn::Vec<DPhase32>{_mm256_mask_loadu_epi32(
                                               _mm256_maskz_loadu_epi32(loBits_, p + lo_), hiBits_, hi(p))});
#endif
        if constexpr (kMaskedLoads) {
            const auto first = hn::MaskedLoad(maskOf(d32, loBits_), d32, p + lo_);
            const auto second = hn::MaskedLoad(maskOf(d32, hiBits_), d32, hi(p));
            return hn::PromoteTo(DPhase(), hn::Or(first, second));
        } else {
            const auto ph = hn::PromoteTo(DPhase(), hn::IfThenElse(maskOf(d32, hiBits_), hn::LoadU(d32, hi(p)),
                                                                    hn::LoadU(d32, p + lo_)));
            return hn::IfThenElseZero(hn::RebindMask(DPhase(), mask()), ph);
        }
    }
    /// j's shares of a pair term, for the lanes in `m` (a subset of mask()): a[index(k)] += va,
    /// b[index(k)] -= vb, c[index(k)] -= vc lane k (drho, ax, ay in the pair loop).
    void share(Real* a, VReal va, Real* b, VReal vb, Real* c, VReal vc, MReal m) const noexcept {
        if constexpr (kMaskedStores) {
            // Both runs' lanes in one vector, one operation, a masked store for each run.
            const MReal mlo = hn::And(m, loM_), mhi = hn::And(m, hiM_);
            updateMasked<false>(a, va, mlo, mhi);
            updateMasked<true>(b, vb, mlo, mhi);
            updateMasked<true>(c, vc, mlo, mhi);
        } else {
            // Lane by lane, the three arrays together (one pass over the mask's bits): the same
            // operations, so the same rounding, as vector ones.
            alignas(64) Real la[kLanes], lb[kLanes], lc[kLanes];
            const DReal d;
            hn::Store(va, d, la);
            hn::Store(vb, d, lb);
            hn::Store(vc, d, lc);
            forLanes(m, [&](std::uint32_t k, std::uint32_t j) {
                a[j] += la[k];
                b[j] -= lb[k];
                c[j] -= lc[k];
            });
        }
    }
    /// Two more shares for the lanes in `m`: a[index(k)] -= va, b[index(k)] -= vb lane k (the
    /// pair loop's particle-shifting sums, on the steps that shift), as `share` writes them.
    void subtract(Real* a, VReal va, Real* b, VReal vb, MReal m) const noexcept {
        if constexpr (kMaskedStores) {
            const MReal mlo = hn::And(m, loM_), mhi = hn::And(m, hiM_);
            updateMasked<true>(a, va, mlo, mhi);
            updateMasked<true>(b, vb, mlo, mhi);
        } else {
            alignas(64) Real la[kLanes], lb[kLanes];
            const DReal d;
            hn::Store(va, d, la);
            hn::Store(vb, d, lb);
            forLanes(m, [&](std::uint32_t k, std::uint32_t j) {
                a[j] -= la[k];
                b[j] -= lb[k];
            });
        }
    }

private:
    static constexpr std::size_t kLanes = hn::MaxLanes(DReal());
    /// p[index(k)] += v (or -=) lane k for the lanes of mlo (first run) and mhi (second run):
    /// one read of both runs, one operation, a masked store for each run.
    template <bool Subtract>
    void updateMasked(Real* p, VReal v, MReal mlo, MReal mhi) const noexcept {
        const DReal d;
        const VReal cur = loadLanes(p, mlo, mhi);
        const VReal out = Subtract ? hn::Sub(cur, v) : hn::Add(cur, v);
        hn::BlendedStore(out, mlo, d, p + lo_);
        hn::BlendedStore(out, mhi, d, hi(p));
    }
    /// f(k, index(k)) for each lane k of m, in lane order.
    template <class F>
    void forLanes(MReal m, F&& f) const noexcept {
        alignas(8) std::uint8_t bits[8] = {};
        hn::StoreMaskBits(DReal(), m, bits);
        for (std::uint32_t k = 0; k < kLanes; ++k) {
            if (!(bits[0] >> k & 1u)) continue;
            f(k, (loBits_ >> k & 1u) ? lo_ + k : static_cast<std::uint32_t>(hiBase_ + static_cast<std::int32_t>(k)));
        }
    }
    /// Lane k = p[index(k)] for the lanes of lo (first run) and hi (second run).
    VReal loadLanes(const Real* p, MReal lo, MReal hi) const noexcept {
        const DReal d;
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
        // One merging masked load for the second run instead of a load and a blend.
        if constexpr (hn::MaxLanes(DReal()) == 8)
            return VReal{_mm512_mask_loadu_pd(_mm512_maskz_loadu_pd(lo.raw, p + lo_), hi.raw, this->hi(p))};
#endif
        if constexpr (kMaskedLoads) return hn::IfThenElse(hi, hn::MaskedLoad(hi, d, this->hi(p)), hn::MaskedLoad(lo, d, p + lo_));
        else return hn::IfThenElse(hi, hn::LoadU(d, this->hi(p)), hn::LoadU(d, p + lo_));
    }
    /// The mask of lanes whose bits are set: AVX-512 takes the bits as they are; the others
    /// load it from a table of every pattern (one load instead of Highway's broadcast, and and
    /// compare; the AVX2 pair loop at 20k: 1,282 against 1,312 us, best of 5, within the noise).
    template <class D>
    static hn::Mask<D> maskOf(D d, std::uint8_t bits) noexcept {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
        return hn::LoadMaskBits(d, &bits);
#else
        using T = hn::TFromD<D>;
        using TI = hwy::MakeSigned<T>;
        constexpr std::size_t kN = hn::MaxLanes(D());
        static_assert(kN <= 4, "a table of 2^N patterns");
        alignas(32) static constexpr auto kTable = [] {
            std::array<std::array<TI, kN>, std::size_t{1} << kN> t{};
            for (std::size_t b = 0; b < t.size(); ++b)
                for (std::size_t k = 0; k < kN; ++k) t[b][k] = (b >> k & 1u) ? TI{-1} : TI{0};
            return t;
        }();
        const hn::RebindToSigned<D> di;
        return hn::RebindMask(d, hn::MaskFromVec(hn::Load(di, kTable[bits].data())));
#endif
    }
    /// p + hiBase, formed as an integer (hiBase may lie a few below 0).
    template <class T>
    T* hi(T* p) const noexcept {
        return reinterpret_cast<T*>(reinterpret_cast<std::intptr_t>(p) +
                                    static_cast<std::intptr_t>(hiBase_) * static_cast<std::intptr_t>(sizeof(T)));
    }
    std::uint32_t lo_;
    std::int32_t hiBase_;
    std::uint8_t loBits_, hiBits_;
    MReal loM_, hiM_, m_;
};

}  // namespace rbcsph::neighbor::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
