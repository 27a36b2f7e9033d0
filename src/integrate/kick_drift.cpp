// The kicks, the drift and the screen (integrate/kick_drift.hpp), written once against Google
// Highway and compiled for every SIMD target: this file includes itself once per target
// (hwy/foreach_target.h). The per-particle formulas are the functions named *Lanes below; the
// loops run whole vectors and the last particles of a range one lane at a time (the same
// operations), so a particle's result does not depend on where a range starts.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "integrate/kick_drift.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

#include <algorithm>

#include "integrate/kick_drift.hpp"
#include "simd/chunks.hpp"

#ifndef RBCSPH_INTEGRATE_KICK_ARRAYS_
#define RBCSPH_INTEGRATE_KICK_ARRAYS_
namespace rbcsph::integrate {
namespace {
/// The arrays the kicks and the drift touch, as raw pointers.
struct KickArrays {
    Real *x, *y, *vx, *vy, *rho;
    const Real *ax, *ay, *drho, *rho0;
    const std::int32_t* phase;
};
KickArrays kickArrays(ParticleSet& ps) {
    return {ps.x.data(),  ps.y.data(),  ps.vx.data(),   ps.vy.data(),   ps.rho.data(),
            ps.ax.data(), ps.ay.data(), ps.drho.data(), ps.rho0.data(), ps.phase.data()};
}
}  // namespace
/// One target's kernels.
struct KickKernels {
    Real (*kickDrift)(const KickArrays&, const KickDriftStep&, std::size_t, std::size_t);
    Real (*kickAndScreen)(const KickArrays&, Real, const StateScreen&, std::size_t, std::size_t);
    Real (*screen)(const KickArrays&, const StateScreen&, std::size_t, std::size_t);
};
}  // namespace rbcsph::integrate
#endif

HWY_BEFORE_NAMESPACE();
namespace rbcsph::integrate::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
constexpr auto kWall = static_cast<std::int64_t>(Phase::Wall);

template <class D>
hn::Mask<D> wallLanes(D d, const std::int32_t* phase, std::size_t i) {
    const hn::Rebind<std::int32_t, D> d32;
    const hn::Rebind<std::int64_t, D> d64;
    return hn::RebindMask(d, hn::Eq(hn::PromoteTo(d64, hn::LoadU(d32, phase + i)), hn::Set(d64, kWall)));
}

/// Box::wrapXOnce of every lane: x into [xlo, xhi) after a move shorter than the box (a closed
/// box: unchanged).
template <class D>
hn::Vec<D> wrapXOnce(D d, const Box& box, hn::Vec<D> x) {
    if (!box.periodic) return x;
    const auto xlo = hn::Set(d, box.xlo), xhi = hn::Set(d, box.xhi), lx = hn::Set(d, box.lx());
    auto s = hn::IfThenElse(hn::Lt(x, xlo), hn::Add(x, lx), hn::IfThenElse(hn::Ge(x, xhi), hn::Sub(x, lx), x));
    s = hn::IfThenElse(hn::Ge(s, xhi), hn::Sub(s, lx), s);  // round-off at the upper edge, as Box::wrapX
    return hn::IfThenElse(hn::Lt(s, xlo), xlo, s);
}

/// Kick and drift of lanes [i, i + Lanes(d)); with Disp, the lanes' largest squared
/// displacement from (x0, y0) joins `worst` (a NaN does not: it compares false).
template <bool Disp, class D>
void kickDriftLanes(D d, const KickArrays& a, const KickDriftStep& st, std::size_t i, hn::Vec<D>& worst) {
    const auto wall = wallLanes(d, a.phase, i);
    const auto k = hn::IfThenElseZero(hn::Not(wall), hn::Set(d, st.dtKick));
    const auto dt = hn::IfThenElse(wall, hn::Set(d, st.wallsMove ? st.dtDrift : 0.0), hn::Set(d, st.dtDrift));
    const auto u = hn::MulAdd(k, hn::LoadU(d, a.ax + i), hn::LoadU(d, a.vx + i));
    const auto w = hn::MulAdd(k, hn::LoadU(d, a.ay + i), hn::LoadU(d, a.vy + i));
    hn::StoreU(u, d, a.vx + i);
    hn::StoreU(w, d, a.vy + i);
    hn::StoreU(hn::MulAdd(k, hn::LoadU(d, a.drho + i), hn::LoadU(d, a.rho + i)), d, a.rho + i);
    const auto xn = wrapXOnce(d, *st.box, hn::MulAdd(dt, u, hn::LoadU(d, a.x + i)));
    const auto yn = hn::MulAdd(dt, w, hn::LoadU(d, a.y + i));
    hn::StoreU(xn, d, a.x + i);
    hn::StoreU(yn, d, a.y + i);
    if constexpr (Disp) {
        // Box::minimumImageDistance2 (1/lx is 0 for a closed box: no image).
        auto dx = hn::Sub(xn, hn::LoadU(d, st.x0 + i));
        const auto dy = hn::Sub(yn, hn::LoadU(d, st.y0 + i));
        dx = hn::NegMulAdd(hn::Set(d, st.box->lx()), hn::Round(hn::Mul(dx, hn::Set(d, st.box->invLxImage()))), dx);
        const auto d2 = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
        worst = hn::IfThenElse(hn::Gt(d2, worst), d2, worst);
    }
}

/// The screen of one vector of particles (integrate/kick_drift.hpp, StateScreen): per lane 0
/// if it passes, > 0 or NaN if not.
template <class D>
hn::Vec<D> screenLanes(D d, const StateScreen& sc, hn::Vec<D> x, hn::Vec<D> y, hn::Vec<D> vx, hn::Vec<D> vy,
                       hn::Vec<D> ax, hn::Vec<D> ay, hn::Vec<D> rho, hn::Vec<D> rho0) {
    const auto finite = hn::Add(hn::Add(hn::Add(hn::Sub(x, x), hn::Sub(y, y)), hn::Add(hn::Sub(vx, vx), hn::Sub(vy, vy))),
                                hn::Add(hn::Sub(ax, ax), hn::Sub(ay, ay)));
    const auto inside = hn::And(hn::And(hn::Ge(y, hn::Set(d, sc.ylo)), hn::Le(y, hn::Set(d, sc.yhi))),
                                hn::And(hn::Ge(x, hn::Set(d, sc.xlo)), hn::Lt(x, hn::Set(d, sc.xhi))));
    const auto one = hn::Set(d, 1.0), zero = hn::Zero(d);
    return hn::Add(hn::Add(finite, hn::IfThenElse(inside, zero, one)),
                   hn::Add(hn::IfThenElse(hn::Ge(rho, hn::Mul(rho0, hn::Set(d, sc.lo))), zero, one),
                           hn::IfThenElse(hn::Le(rho, hn::Mul(rho0, hn::Set(d, sc.hi))), zero, one)));
}

/// The second kick of lanes [i, i + Lanes(d)), screened; the rejects join `bad`.
template <class D>
void kickAndScreenLanes(D d, const KickArrays& a, Real dt, const StateScreen& sc, std::size_t i, hn::Vec<D>& bad) {
    const auto k = hn::IfThenElseZero(hn::Not(wallLanes(d, a.phase, i)), hn::Set(d, dt));
    const auto ax = hn::LoadU(d, a.ax + i), ay = hn::LoadU(d, a.ay + i);
    const auto u = hn::MulAdd(k, ax, hn::LoadU(d, a.vx + i));
    const auto w = hn::MulAdd(k, ay, hn::LoadU(d, a.vy + i));
    const auto r = hn::MulAdd(k, hn::LoadU(d, a.drho + i), hn::LoadU(d, a.rho + i));
    hn::StoreU(u, d, a.vx + i);
    hn::StoreU(w, d, a.vy + i);
    hn::StoreU(r, d, a.rho + i);
    bad = hn::Add(bad, screenLanes(d, sc, hn::LoadU(d, a.x + i), hn::LoadU(d, a.y + i), u, w, ax, ay, r,
                                   hn::LoadU(d, a.rho0 + i)));
}

/// f(d, i, acc) for whole vectors of [begin, end), then one lane at a time; the sum (Sum) or the
/// largest value (not Sum) of the lanes of the accumulators.
template <bool Sum, class F>
Real overRange(std::size_t begin, std::size_t end, F&& f) {
    const hn::CappedTag<Real, 8> d;
    const hn::CappedTag<Real, 1> d1;
    constexpr std::size_t kN = hn::MaxLanes(hn::CappedTag<Real, 8>());
    auto acc = hn::Zero(d);
    auto acc1 = hn::Zero(d1);
    std::size_t i = begin;
    for (; i + kN <= end; i += kN) f(d, i, acc);
    for (; i < end; ++i) f(d1, i, acc1);
    if constexpr (Sum) return hn::GetLane(hn::SumOfLanes(d, acc)) + hn::GetLane(acc1);
    else return std::max(hn::GetLane(hn::MaxOfLanes(d, acc)), hn::GetLane(acc1));
}

Real kickDrift(const KickArrays& a, const KickDriftStep& st, std::size_t begin, std::size_t end) {
    if (st.x0 != nullptr && st.y0 != nullptr)
        return overRange<false>(begin, end, [&](auto d, std::size_t i, auto& w) { kickDriftLanes<true>(d, a, st, i, w); });
    return overRange<false>(begin, end, [&](auto d, std::size_t i, auto& w) { kickDriftLanes<false>(d, a, st, i, w); });
}

Real kickAndScreen(const KickArrays& a, Real dt, const StateScreen& sc, std::size_t begin, std::size_t end) {
    return overRange<true>(begin, end, [&](auto d, std::size_t i, auto& bad) { kickAndScreenLanes(d, a, dt, sc, i, bad); });
}

Real screen(const KickArrays& a, const StateScreen& sc, std::size_t begin, std::size_t end) {
    return overRange<true>(begin, end, [&](auto d, std::size_t i, auto& bad) {
        bad = hn::Add(bad, screenLanes(d, sc, hn::LoadU(d, a.x + i), hn::LoadU(d, a.y + i), hn::LoadU(d, a.vx + i),
                                       hn::LoadU(d, a.vy + i), hn::LoadU(d, a.ax + i), hn::LoadU(d, a.ay + i),
                                       hn::LoadU(d, a.rho + i), hn::LoadU(d, a.rho0 + i)));
    });
}

const KickKernels* targetKernels() {
    static const KickKernels k{&kickDrift, &kickAndScreen, &screen};
    return &k;
}

}  // namespace rbcsph::integrate::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace rbcsph::integrate {
HWY_EXPORT(targetKernels);

namespace {
const KickKernels& kickKernels(simd::Target t) { return *HWY_DISPATCH_TABLE(targetKernels)[simd::dispatchIndex(t)](); }
}  // namespace

Real kickDriftRange(ParticleSet& ps, const KickDriftStep& step, std::size_t begin, std::size_t end,
                    simd::Target target) {
    return kickKernels(target).kickDrift(kickArrays(ps), step, begin, end);
}

Real kickAndScreenRange(ParticleSet& ps, Real dt, const StateScreen& screen, std::size_t begin, std::size_t end,
                        simd::Target target) {
    return kickKernels(target).kickAndScreen(kickArrays(ps), dt, screen, begin, end);
}

Real screenRange(const ParticleSet& ps, const StateScreen& screen, std::size_t begin, std::size_t end,
                 simd::Target target) {
    // The screen only reads: the arrays' pointers are those of a kick that writes nothing.
    return kickKernels(target).screen(kickArrays(const_cast<ParticleSet&>(ps)), screen, begin, end);
}

Real kickDrift(ParticleSet& ps, const Box& box, Real dtKick, Real dtDrift, const Real* x0, const Real* y0,
               bool wallsMove, simd::Target target) {
    const simd::Target t = simd::resolve(target);
    const KickDriftStep step{&box, dtKick, dtDrift, x0, y0, wallsMove};
    const std::size_t n = ps.size(), chunks = simd::chunkCount(n);
    Real worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n >= kParallelMinParticles)
    for (std::size_t c = 0; c < chunks; ++c)
        worst = std::max(worst, kickDriftRange(ps, step, c * simd::kChunk, std::min(n, (c + 1) * simd::kChunk), t));
    return worst;
}

bool kickAndScreen(ParticleSet& ps, Real dt, const StateScreen& screen, simd::Target target) {
    const simd::Target t = simd::resolve(target);
    const std::size_t n = ps.size(), chunks = simd::chunkCount(n);
    // One reduction (a Real): 0 if every particle passes, > 0 or NaN otherwise.
    Real bad = 0;
#pragma omp parallel for schedule(static) reduction(+ : bad) if (n >= kParallelMinParticles)
    for (std::size_t c = 0; c < chunks; ++c)
        bad += kickAndScreenRange(ps, dt, screen, c * simd::kChunk, std::min(n, (c + 1) * simd::kChunk), t);
    return bad == 0;
}

bool passesScreen(const ParticleSet& ps, const StateScreen& screen, simd::Target target) {
    const simd::Target t = simd::resolve(target);
    const std::size_t n = ps.size(), chunks = simd::chunkCount(n);
    Real bad = 0;
#pragma omp parallel for schedule(static) reduction(+ : bad) if (n >= kParallelMinParticles)
    for (std::size_t c = 0; c < chunks; ++c)
        bad += screenRange(ps, screen, c * simd::kChunk, std::min(n, (c + 1) * simd::kChunk), t);
    return bad == 0;
}

}  // namespace rbcsph::integrate
#endif
