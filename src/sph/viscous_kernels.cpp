// The vector kernel of the implicit viscous operator, written once and compiled for every SIMD
// target: this file includes itself once per target (hwy/foreach_target.h); the header says what
// it computes, sph/viscous_operator.hpp the system. The pair weight is the Morris term of
// sph/viscosity_morris1997.hpp with the spline and interface factor of sph/kernel-inl.hpp, the
// ones the explicit pair loop uses.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sph/viscous_kernels.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

#include "neighbor/batch_lanes-inl.hpp"
#include "simd/math-inl.hpp"
#include "sph/kernel-inl.hpp"
#include "sph/viscous_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace rbcsph::sph::viscous::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using neighbor::HWY_NAMESPACE::BatchLanes;
using neighbor::HWY_NAMESPACE::DPhase;
using neighbor::HWY_NAMESPACE::DReal;
using neighbor::HWY_NAMESPACE::MReal;
using neighbor::HWY_NAMESPACE::VReal;
using sph::HWY_NAMESPACE::SplineLanes;
constexpr std::size_t kLanes = hn::MaxLanes(DReal());
constexpr auto kWall = static_cast<std::int64_t>(Phase::Wall);

/// Uniform: every candidate of i has i's mass and viscosity (m_j = m_i, mu_ij = 2 mu_i exactly:
/// the interface factor is 1), so neither is loaded and the factor's division is skipped (the
/// same bits as the general form).
template <bool Wrap, bool Uniform>
void slotsOf(const SlotInputs& in, std::size_t i, const SplineLanes<DReal>& spline) {
    const DReal d;
    const VReal zero = hn::Zero(d), rc2 = hn::Set(d, in.rc2), eta2 = hn::Set(d, in.eta2), lx = hn::Set(d, in.lx),
                invLx = hn::Set(d, in.invLx), safe2 = hn::Set(d, in.kernel.h * in.kernel.h);
    const VReal xi = hn::Set(d, in.x[i]), yi = hn::Set(d, in.y[i]);
    // i's factors of the weight: dt m_i, 1/rho_i, mu_i.
    const VReal dtmi = hn::Set(d, in.dt * in.m[i]), iri = hn::Set(d, in.ir[i]), mui = hn::Set(d, in.mu[i]),
                mi = hn::Set(d, in.m[i]);
    const bool iWall = in.phase[i] == static_cast<std::int32_t>(Phase::Wall);
    const auto wallPhase = hn::Set(DPhase(), kWall);
    for (std::uint32_t b = in.batchStart[i]; b < in.batchStart[i + 1]; ++b) {
        const BatchLanes bl(in.batches[b]);
        VReal dx = hn::Sub(xi, bl.load(in.x));
        if constexpr (Wrap) dx = hn::NegMulAdd(lx, hn::Round(hn::Mul(dx, invLx)), dx);
        const VReal dy = hn::Sub(yi, bl.load(in.y));
        const VReal r2raw = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
        const MReal near = bl.within(r2raw, zero, rc2);
        Real* const ws = in.w + b * kLanes;
        Real* const wk = in.wallK + b * kLanes;
        if (hn::AllFalse(d, near)) {
            hn::StoreU(zero, d, ws);
            hn::StoreU(zero, d, wk);
            continue;
        }
        const MReal jWall = hn::RebindMask(d, hn::Eq(bl.loadPhase(in.phase), wallPhase));
        // Pairs: lanes not wall-wall; fluid-wall lanes: one of the two a wall.
        const MReal pair = iWall ? hn::AndNot(jWall, near) : near;
        const MReal wall = iWall ? pair : hn::And(jWall, near);
        const VReal r2 = hn::IfThenElse(near, r2raw, safe2);  // a harmless distance off `near`
        const auto dist = simd::HWY_NAMESPACE::distanceTerms(d, r2, eta2);
        const VReal F = sph::HWY_NAMESPACE::gradFactor(spline, dist.r, dist.ir);
        VReal muij = hn::Add(mui, mui), mj = mi;
        if constexpr (!Uniform) {
            const VReal muj = bl.load(in.mu);
            muij = hn::Mul(hn::Add(mui, muj), sph::HWY_NAMESPACE::interfaceFactor(d, mui, muj));
            mj = bl.load(in.m);
        }
        // w = dt m_i m_j (-mu_ij F r^2/(r^2 + eta^2)) /(rho_i rho_j)
        const VReal c = hn::Mul(hn::Mul(hn::Mul(hn::Neg(F), r2), dist.z), muij);
        const VReal w = hn::Mul(hn::Mul(c, hn::Mul(iri, bl.load(in.ir))), hn::Mul(dtmi, mj));
        hn::StoreU(hn::IfThenElseZero(pair, w), d, ws);
        const VReal q = hn::Mul(dist.r, spline.invH);
        hn::StoreU(hn::IfThenElseZero(wall, sph::HWY_NAMESPACE::kernelValue(spline, q)), d, wk);
    }
}

void slots(const SlotInputs& in, const std::uint8_t* flags, std::size_t begin, std::size_t end) {
    const SplineLanes<DReal> spline(DReal(), in.kernel);
    for (std::size_t i = begin; i < end; ++i) {
        const bool wrap = (flags[i] & kSlotWrap) != 0 && in.invLx != 0, uniform = (flags[i] & kSlotUniform) != 0;
        if (wrap) uniform ? slotsOf<true, true>(in, i, spline) : slotsOf<true, false>(in, i, spline);
        else uniform ? slotsOf<false, true>(in, i, spline) : slotsOf<false, false>(in, i, spline);
    }
}

void apply(const Rows& rows, const Real* HWY_RESTRICT x, Real* HWY_RESTRICT y, std::size_t begin, std::size_t end) {
    // One entry at a time (x_j and y_j side by side), four sums in turn against the
    // multiply-add latency, which bounds this loop. (Two-lane vectors for (x_j, y_j) were no
    // faster on AVX-512 and AVX2, and much slower on the portable fallback.)
    const std::uint32_t* HWY_RESTRICT col = rows.col;
    const Real* HWY_RESTRICT w = rows.w;
    for (std::size_t i = begin; i < end; ++i) {
        Real sx0 = 0, sx1 = 0, sx2 = 0, sx3 = 0, sy0 = 0, sy1 = 0, sy2 = 0, sy3 = 0;
        std::uint32_t e = rows.start[i];
        const std::uint32_t eEnd = rows.start[i + 1];
        for (; e + 4 <= eEnd; e += 4) {
            const std::size_t j0 = 2 * std::size_t{col[e]}, j1 = 2 * std::size_t{col[e + 1]},
                              j2 = 2 * std::size_t{col[e + 2]}, j3 = 2 * std::size_t{col[e + 3]};
            sx0 += w[e] * x[j0];
            sy0 += w[e] * x[j0 + 1];
            sx1 += w[e + 1] * x[j1];
            sy1 += w[e + 1] * x[j1 + 1];
            sx2 += w[e + 2] * x[j2];
            sy2 += w[e + 2] * x[j2 + 1];
            sx3 += w[e + 3] * x[j3];
            sy3 += w[e + 3] * x[j3 + 1];
        }
        for (; e < eEnd; ++e) {
            const std::size_t j = 2 * std::size_t{col[e]};
            sx0 += w[e] * x[j];
            sy0 += w[e] * x[j + 1];
        }
        y[2 * i] = rows.diag[i] * x[2 * i] - ((sx0 + sx1) + (sx2 + sx3));
        y[2 * i + 1] = rows.diag[i] * x[2 * i + 1] - ((sy0 + sy1) + (sy2 + sy3));
    }
}

void applyTwo(const Rows& rows, const Real* HWY_RESTRICT x1, Real* HWY_RESTRICT y1, const Real* HWY_RESTRICT x2,
              Real* HWY_RESTRICT y2, std::size_t begin, std::size_t end) {
    // apply's loop for two vectors at once (the same sums in the same order for each): the
    // entries read once.
    const std::uint32_t* HWY_RESTRICT col = rows.col;
    const Real* HWY_RESTRICT w = rows.w;
    for (std::size_t i = begin; i < end; ++i) {
        Real a[4][4] = {};  // [sum][x1, y1, x2, y2]
        std::uint32_t e = rows.start[i];
        const std::uint32_t eEnd = rows.start[i + 1];
        auto add = [&](std::uint32_t k, Real (&s)[4]) {
            const std::size_t j = 2 * std::size_t{col[k]};
            s[0] += w[k] * x1[j];
            s[1] += w[k] * x1[j + 1];
            s[2] += w[k] * x2[j];
            s[3] += w[k] * x2[j + 1];
        };
        for (; e + 4 <= eEnd; e += 4) {
            add(e, a[0]);
            add(e + 1, a[1]);
            add(e + 2, a[2]);
            add(e + 3, a[3]);
        }
        for (; e < eEnd; ++e) add(e, a[0]);
        const Real di = rows.diag[i];
        y1[2 * i] = di * x1[2 * i] - ((a[0][0] + a[1][0]) + (a[2][0] + a[3][0]));
        y1[2 * i + 1] = di * x1[2 * i + 1] - ((a[0][1] + a[1][1]) + (a[2][1] + a[3][1]));
        y2[2 * i] = di * x2[2 * i] - ((a[0][2] + a[1][2]) + (a[2][2] + a[3][2]));
        y2[2 * i + 1] = di * x2[2 * i + 1] - ((a[0][3] + a[1][3]) + (a[2][3] + a[3][3]));
    }
}

const ViscousKernels* targetKernels() {
    static const ViscousKernels k{neighbor::HWY_NAMESPACE::kLayout, &slots, &apply, &applyTwo};
    return &k;
}

}  // namespace rbcsph::sph::viscous::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace rbcsph::sph::viscous {
HWY_EXPORT(targetKernels);

const ViscousKernels& viscousKernels(simd::Target t) { return *HWY_DISPATCH_TABLE(targetKernels)[simd::dispatchIndex(t)](); }
}  // namespace rbcsph::sph::viscous
#endif
