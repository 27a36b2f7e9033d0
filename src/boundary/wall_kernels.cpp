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
#include "sph/kernel-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace rbcsph::boundary::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using neighbor::HWY_NAMESPACE::BatchLanes;
using neighbor::HWY_NAMESPACE::DReal;
using neighbor::HWY_NAMESPACE::MReal;
using neighbor::HWY_NAMESPACE::VReal;
using simd::HWY_NAMESPACE::PhaseTable;
static_assert(kPhaseCount == 4, "PhaseTable holds 4 phases");

/// The constants of the sums, set up once per call.
struct Constants {
    VReal rc2, invH, one, zero, lx, invLx;
    sph::HWY_NAMESPACE::SplineLanes<DReal> spline;
    PhaseTable<DReal> gx, gy;
    explicit Constants(const WallInputs& in)
        : rc2(hn::Set(DReal(), in.rc2)), invH(hn::Set(DReal(), in.kernel.invH)), one(hn::Set(DReal(), 1.0)),
          zero(hn::Zero(DReal())), lx(hn::Set(DReal(), in.lx)), invLx(hn::Set(DReal(), in.invLx)),
          spline(DReal(), in.kernel), gx(DReal(), in.gx), gy(DReal(), in.gy) {}
};

/// The four sums of wall w, the target's lanes at a time (boundary/wall_kernels.hpp).
template <bool Wrap>
WallSums sumsOf(const Constants& c, const WallInputs& in, std::size_t w, const neighbor::StripList::Batch* bt,
                std::uint32_t nb) {
    const DReal d;
    const VReal xw = hn::Set(d, in.x[w]), yw = hn::Set(d, in.y[w]);
    VReal aw = c.zero, avx = c.zero, avy = c.zero, ap = c.zero;
    for (std::uint32_t b = 0; b < nb; ++b) {
        const BatchLanes bl(bt[b]);
        VReal dx = hn::Sub(xw, bl.load(in.x));
        if constexpr (Wrap) dx = hn::NegMulAdd(c.lx, hn::Round(hn::Mul(dx, c.invLx)), dx);
        const VReal dy = hn::Sub(yw, bl.load(in.y));
        const VReal r2raw = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
        const MReal near = bl.within(r2raw, c.zero, c.rc2);
        if (hn::AllFalse(d, near)) continue;
        const VReal r2 = hn::IfThenElse(near, r2raw, c.one);
        const VReal q = hn::Mul(simd::HWY_NAMESPACE::distance(d, r2), c.invH);
        const VReal W = sph::HWY_NAMESPACE::kernelValue(c.spline, q);
        const auto ph = bl.loadPhase(in.phase);
        const VReal gx = c.gx(d, ph), gy = c.gy(d, ph);
        const VReal pg = hn::MulAdd(bl.load(in.rho), hn::MulAdd(gx, dx, hn::Mul(gy, dy)), bl.load(in.p));
        aw = hn::IfThenElse(near, hn::Add(aw, W), aw);
        avx = hn::IfThenElse(near, hn::MulAdd(bl.load(in.vx), W, avx), avx);
        avy = hn::IfThenElse(near, hn::MulAdd(bl.load(in.vy), W, avy), avy);
        ap = hn::IfThenElse(near, hn::MulAdd(pg, W, ap), ap);
    }
    return {hn::GetLane(hn::SumOfLanes(d, aw)), hn::GetLane(hn::SumOfLanes(d, avx)), hn::GetLane(hn::SumOfLanes(d, avy)),
            hn::GetLane(hn::SumOfLanes(d, ap))};
}

void sums(const WallInputs& in, const WallBatches& wb, std::size_t begin, std::size_t end, WallSums* out) {
    const Constants c(in);
    for (std::size_t k = begin; k < end; ++k) {
        const auto* bt = wb.batches + wb.start[k];
        const std::uint32_t nb = wb.start[k + 1] - wb.start[k];
        out[k] = wb.wrap[k] ? sumsOf<true>(c, in, wb.walls[k], bt, nb) : sumsOf<false>(c, in, wb.walls[k], bt, nb);
    }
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
