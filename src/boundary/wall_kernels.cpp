// The vector kernel of the wall update (Adami 2012), written once and compiled for every SIMD
// target: this file includes itself once per target (hwy/foreach_target.h). The sums are those
// of boundary/wall_adami2012.hpp; the plain reference is wallSumsScalar in wall_adami2012.cpp.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "boundary/wall_kernels.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

#include "boundary/wall_kernels.hpp"
#include "neighbor/batch_lanes-inl.hpp"
#include "simd/math-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace rbcsph::boundary::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using neighbor::HWY_NAMESPACE::BatchLanes;
using neighbor::HWY_NAMESPACE::DReal;
using neighbor::HWY_NAMESPACE::MReal;
using neighbor::HWY_NAMESPACE::VReal;
using simd::HWY_NAMESPACE::PhaseTable;
static_assert(kPhaseCount == 4, "PhaseTable holds 4 phases");

/// The four sums of wall w, the target's lanes at a time (boundary/wall_kernels.hpp).
template <bool Wrap>
WallSums sumsOf(const WallInputs& in, std::size_t w, const neighbor::StripList::Batch* bt, std::uint32_t nb) {
    const DReal d;
    const sph::CubicSpline2D& k = in.kernel;
    const VReal xw = hn::Set(d, in.x[w]), yw = hn::Set(d, in.y[w]), rc2 = hn::Set(d, in.rc2),
                invH = hn::Set(d, k.invH), sigma = hn::Set(d, k.sigma), one = hn::Set(d, 1.0), two = hn::Set(d, 2.0),
                threeHalves = hn::Set(d, 1.5), c075 = hn::Set(d, 0.75), c025 = hn::Set(d, 0.25), zero = hn::Zero(d),
                lx = hn::Set(d, in.lx), invLx = hn::Set(d, in.invLx);
    const PhaseTable<DReal> gxTab(d, in.gx), gyTab(d, in.gy);
    VReal aw = zero, avx = zero, avy = zero, ap = zero;
    for (std::uint32_t b = 0; b < nb; ++b) {
        const BatchLanes bl(bt[b]);
        VReal dx = hn::Sub(xw, bl.load(in.x));
        if constexpr (Wrap) dx = hn::NegMulAdd(lx, hn::Round(hn::Mul(dx, invLx)), dx);
        const VReal dy = hn::Sub(yw, bl.load(in.y));
        const VReal r2raw = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
        const MReal near = hn::And(bl.mask(), hn::And(hn::Lt(r2raw, rc2), hn::Gt(r2raw, zero)));
        if (hn::AllFalse(d, near)) continue;
        const VReal r2 = hn::IfThenElse(near, r2raw, one);
        const VReal ir = simd::HWY_NAMESPACE::reciprocalSqrt(d, r2);
        const VReal q = hn::Mul(hn::Mul(r2, ir), invH);
        const VReal t = hn::Sub(two, q);
        // W = sigma (1 - 1.5 q^2 + 0.75 q^3) for q < 1, sigma 0.25 (2 - q)^3 beyond.
        const VReal q2 = hn::Mul(q, q);
        const VReal inner = hn::MulAdd(q2, hn::MulSub(c075, q, threeHalves), one);
        const VReal outer = hn::Mul(c025, hn::Mul(t, hn::Mul(t, t)));
        const VReal W = hn::Mul(sigma, hn::IfThenElse(hn::Lt(q, one), inner, outer));
        const auto ph = bl.loadPhase(in.phase);
        const VReal gx = gxTab(d, ph), gy = gyTab(d, ph);
        const VReal pg = hn::MulAdd(bl.load(in.rho), hn::MulAdd(gx, dx, hn::Mul(gy, dy)), bl.load(in.p));
        aw = hn::IfThenElse(near, hn::Add(aw, W), aw);
        avx = hn::IfThenElse(near, hn::MulAdd(bl.load(in.vx), W, avx), avx);
        avy = hn::IfThenElse(near, hn::MulAdd(bl.load(in.vy), W, avy), avy);
        ap = hn::IfThenElse(near, hn::MulAdd(pg, W, ap), ap);
    }
    return {hn::GetLane(hn::SumOfLanes(d, aw)), hn::GetLane(hn::SumOfLanes(d, avx)), hn::GetLane(hn::SumOfLanes(d, avy)),
            hn::GetLane(hn::SumOfLanes(d, ap))};
}

WallSums sums(const WallInputs& in, std::size_t w, const neighbor::StripList::Batch* bt, std::uint32_t nb, bool wrap) {
    return wrap ? sumsOf<true>(in, w, bt, nb) : sumsOf<false>(in, w, bt, nb);
}

const WallKernels* targetKernels() {
    static const WallKernels k{neighbor::HWY_NAMESPACE::kLayout, &sums};
    return &k;
}

}  // namespace rbcsph::boundary::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace rbcsph::boundary::kernels {
HWY_EXPORT(targetKernels);

const WallKernels& wallKernels(simd::Target t) { return *HWY_DISPATCH_TABLE(targetKernels)[simd::dispatchIndex(t)](); }
}  // namespace rbcsph::boundary::kernels
#endif
