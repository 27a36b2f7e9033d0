// The vector kernels of FluidForces, written once and compiled for every SIMD target: this file
// includes itself once per target (hwy/foreach_target.h); sph/fluid_kernels.hpp says what each
// kernel does. The pair loop's formula is that of sph/fluid_forces.hpp, and its plain reference
// (pairHalfScalar, and the gather over a CellList) is in sph/fluid_forces.cpp.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sph/fluid_kernels.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

#include "neighbor/batch_lanes-inl.hpp"
#include "simd/math-inl.hpp"
#include "sph/kernel-inl.hpp"
#include "sph/fluid_kernels.hpp"

HWY_BEFORE_NAMESPACE();
namespace rbcsph::sph::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using neighbor::HWY_NAMESPACE::BatchLanes;
using neighbor::HWY_NAMESPACE::DPhase;
using neighbor::HWY_NAMESPACE::DReal;
using neighbor::HWY_NAMESPACE::MReal;
using neighbor::HWY_NAMESPACE::VReal;
using simd::HWY_NAMESPACE::PhaseTable;
using sph::HWY_NAMESPACE::gradFactor;
using sph::HWY_NAMESPACE::interfaceFactor;
using sph::HWY_NAMESPACE::SplineLanes;
static_assert(kPhaseCount == 4, "PhaseTable holds 4 phases");

constexpr auto kWall = static_cast<std::int64_t>(Phase::Wall);

/// Particles [run.i0, run.i1), 8 (or the target's) lanes at a time with lane masks (no branches
/// on the data): the i sums in registers, the j contributions added to memory at once (the
/// masked read-modify-write of BatchLanes). 1/r and 1/(r^2 + eta^2) to round-off
/// (simd/math-inl.hpp). Rep: some pair of i has repulsion wired; Walls: i is a wall or has wall
/// candidates (wall-wall pairs skipped, walls' own rates left alone, their extrapolated
/// velocity in the viscous term); Uniform: every candidate has i's mass and viscosity (m_j =
/// m_i: i's and j's shares are the same products). One call runs a whole run of particles, so
/// the constants are set up once per run, not once per particle.
template <bool Wrap, bool Rep, bool Walls, bool Uniform, bool Shift>
void pairRun(const PairInputs& in, const PairRun& run) {
    const DReal d;
    const DPhase di;
    // Local, unaliased copies: the stores to the rates cannot change them, so they stay in
    // registers across the batches.
    const Real* __restrict xs = in.x;
    const Real* __restrict ys = in.y;
    const Real* __restrict vxs = in.vx;
    const Real* __restrict vys = in.vy;
    const Real* __restrict wvxs = in.wvx;
    const Real* __restrict wvys = in.wvy;
    const Real* __restrict ms = in.m;
    const Real* __restrict prs = in.pr;
    const Real* __restrict irs = in.ir;
    const Real* __restrict muIrs = in.muIr;
    const Real* __restrict mus = in.mu;
    const std::int32_t* __restrict phases = in.phase;
    Real* const drhoOut = in.drho;
    Real* const axOut = in.ax;
    Real* const ayOut = in.ay;
    const VReal zero = hn::Zero(d);
    const VReal rc2 = hn::Set(d, in.rc2), eta2 = hn::Set(d, in.eta2), lx = hn::Set(d, in.lx),
                invLx = hn::Set(d, in.invLx), mui = hn::Set(d, run.mu), muMat = hn::Set(d, run.muMaterial);
    const SplineLanes<DReal> spline(d, in.invH, in.sigma, in.fInA, in.fInB, in.fOut);  // sigma: W for the shift
    Real* const sxOut = in.sx;
    Real* const syOut = in.sy;
    const VReal shiftInvWdx = hn::Set(d, in.shiftInvWdx), shiftR = hn::Set(d, in.shiftR), one = hn::Set(d, 1.0);
    PhaseTable<DReal> tabD, tabDj, tabR;
    if constexpr (Rep) {
        tabD = PhaseTable<DReal>(d, run.rep->D);
        tabDj = PhaseTable<DReal>(d, run.rep->Dj);
        tabR = PhaseTable<DReal>(d, run.rep->r0sq);
    }
    const auto wallPhase = hn::Set(di, kWall);
    const bool iWall = run.wall;
    const neighbor::StripList::Batch* bt = run.bt;
    for (std::size_t i = run.i0; i < run.i1; ++i) {
        const VReal xi = hn::Set(d, xs[i]), yi = hn::Set(d, ys[i]), vxi = hn::Set(d, vxs[i]), vyi = hn::Set(d, vys[i]),
                    pri = hn::Set(d, prs[i]), mi = hn::Set(d, ms[i]);
        VReal vvxi = zero, vvyi = zero, iri = zero, twoMuIri = zero;
        if constexpr (Walls) {
            vvxi = hn::Set(d, iWall ? wvxs[i] : vxs[i]);
            vvyi = hn::Set(d, iWall ? wvys[i] : vys[i]);
        }
        if constexpr (Uniform) twoMuIri = hn::Set(d, 2.0 * run.mu * irs[i]);
        else iri = hn::Set(d, irs[i]);
        const neighbor::StripList::Batch* const btEnd = bt + (run.batchStart[i + 1] - run.batchStart[i]);
        VReal sr = zero, sx = zero, sy = zero, ssx = zero, ssy = zero;
        VReal voli = zero;
        if constexpr (Shift) voli = hn::Set(d, ms[i] * irs[i]);
        for (; bt != btEnd; ++bt) {
            const BatchLanes bl(*bt);
            VReal dx = hn::Sub(xi, bl.load(xs));
            if constexpr (Wrap) dx = hn::NegMulAdd(lx, hn::Round(hn::Mul(dx, invLx)), dx);
            const VReal dy = hn::Sub(yi, bl.load(ys));
            const VReal r2 = hn::MulAdd(dx, dx, hn::Mul(dy, dy));
            MReal near = bl.within(r2, zero, rc2);
            if (hn::AllFalse(d, near)) continue;
            hn::Vec<DPhase> ph = hn::Zero(di);
            MReal store = near;  // lanes whose j receives its share (not walls)
            if constexpr (Rep || Walls) ph = bl.loadPhase(phases);
            if constexpr (Walls) {
                store = hn::And(near, hn::RebindMask(d, hn::Ne(ph, wallPhase)));
                if (iWall) near = store;
                if (hn::AllFalse(d, near)) continue;
            }
            // Lanes off `near` compute garbage (even 1/0) that no sum or store ever takes.
            const auto dist = simd::HWY_NAMESPACE::distanceTerms(d, r2, eta2);
            const VReal r = dist.r, ir = dist.ir, z = dist.z;  // r, 1/r, 1/(r^2 + eta^2)
            const VReal F = gradFactor(spline, r, ir);
            // Uniform: m_i F, so that C, P, V and T below come out multiplied by the mass.
            const VReal Fm = Uniform ? hn::Mul(mi, F) : F;
            const VReal vxj = bl.load(vxs), vyj = bl.load(vys);
            const VReal dvx = hn::Sub(vxi, vxj);
            const VReal dvy = hn::Sub(vyi, vyj);
            const VReal C = hn::Mul(Fm, hn::MulAdd(dvx, dx, hn::Mul(dvy, dy)));
            const VReal P = hn::Mul(Fm, hn::Add(pri, bl.load(prs)));
            // V = F r^2/(r^2 + eta^2) (mu_i + mu_j)/(rho_i rho_j); Uniform: 2 mu_i/rho_i x 1/rho_j.
            VReal V;
            if constexpr (Uniform)
                V = hn::Mul(hn::Mul(Fm, r2), hn::Mul(z, hn::Mul(twoMuIri, bl.load(irs))));
            else {
                V = hn::Mul(hn::Mul(hn::Mul(F, r2), hn::Mul(z, iri)), hn::MulAdd(mui, bl.load(irs), bl.load(muIrs)));
                // Issue 14: times the interface factor s_ij = 1 - ((mu_i - mu_j)/(mu_i + mu_j))^2
                // (interfaceViscosityFactor: exactly 1 for equal viscosities; the division by 1
                // where both are 0).
                V = hn::Mul(V, interfaceFactor(d, muMat, bl.load(mus)));
            }
            VReal wdvx = dvx, wdvy = dvy;
            if constexpr (Walls) {
                // Wall lanes take the wall's extrapolated velocity in the viscous term.
                const MReal wallLanes = hn::AndNot(store, near);
                wdvx = hn::Sub(vvxi, bl.load(wvxs, wallLanes, vxj));
                wdvy = hn::Sub(vvyi, bl.load(wvys, wallLanes, vyj));
            }
            const VReal tx = hn::NegMulAdd(P, dx, hn::Mul(V, wdvx));
            const VReal ty = hn::NegMulAdd(P, dy, hn::Mul(V, wdvy));
            // i's share m_j T, j's share m_i T (the same when Uniform: T already holds m).
            const VReal mj = Uniform ? mi : bl.load(ms);
            VReal six = Uniform ? tx : hn::Mul(mj, tx), siy = Uniform ? ty : hn::Mul(mj, ty);
            VReal sjx = Uniform ? tx : hn::Mul(mi, tx), sjy = Uniform ? ty : hn::Mul(mi, ty);
            if constexpr (Rep) {
                const VReal r0sq = tabR(d, ph);
                const MReal close = hn::And(near, hn::Lt(r2, r0sq));
                if (!hn::AllFalse(d, close)) {
                    const VReal ir2 = hn::Mul(ir, ir);
                    const VReal s2 = hn::Mul(r0sq, ir2);
                    const VReal s4 = hn::Mul(s2, s2);
                    const VReal g = hn::Mul(hn::MulSub(hn::Mul(s4, s4), s4, s4), ir2);
                    const VReal gi = hn::Mul(tabD(d, ph), g);
                    const VReal gj = hn::Mul(tabDj(d, ph), g);
                    six = hn::IfThenElse(close, hn::MulAdd(gi, dx, six), six);
                    siy = hn::IfThenElse(close, hn::MulAdd(gi, dy, siy), siy);
                    sjx = hn::IfThenElse(close, hn::MulAdd(gj, dx, sjx), sjx);
                    sjy = hn::IfThenElse(close, hn::MulAdd(gj, dy, sjy), sjy);
                }
            }
            const VReal mC = Uniform ? C : hn::Mul(mi, C);  // j's share; i's too when Uniform
            sr = hn::IfThenElse(near, Uniform ? hn::Add(sr, mC) : hn::MulAdd(mj, C, sr), sr);
            sx = hn::IfThenElse(near, hn::Add(sx, six), sx);
            sy = hn::IfThenElse(near, hn::Add(sy, siy), sy);
            // j's share: drho_j += m_i C, a_j -= m_i T + g_ji r_ij.
            bl.share(drhoOut, mC, axOut, sjx, ayOut, sjy, store);
            if constexpr (Shift) {
                // g = [1 + R (W/W(dx))^4] F; i's sum gains V_j g r_ij, j's loses V_i g r_ij.
                const VReal w = hn::Mul(sph::HWY_NAMESPACE::kernelValue(spline, hn::Mul(r, spline.invH)), shiftInvWdx);
                const VReal w2 = hn::Mul(w, w);
                const VReal g = hn::Mul(hn::MulAdd(shiftR, hn::Mul(w2, w2), one), F);
                const VReal gj = hn::Mul(hn::Mul(mj, bl.load(irs)), g);
                ssx = hn::IfThenElse(near, hn::MulAdd(gj, dx, ssx), ssx);
                ssy = hn::IfThenElse(near, hn::MulAdd(gj, dy, ssy), ssy);
                const VReal gi = hn::Mul(voli, g);
                bl.subtract(sxOut, hn::Mul(gi, dx), syOut, hn::Mul(gi, dy), store);
            }
        }
        // i's own sums join the shares it has had so far (walls keep their zero rates).
        if (!iWall) {
            drhoOut[i] += hn::GetLane(hn::SumOfLanes(d, sr));
            axOut[i] += hn::GetLane(hn::SumOfLanes(d, sx));
            ayOut[i] += hn::GetLane(hn::SumOfLanes(d, sy));
            if constexpr (Shift) {
                sxOut[i] += hn::GetLane(hn::SumOfLanes(d, ssx));
                syOut[i] += hn::GetLane(hn::SumOfLanes(d, ssy));
            }
        }
    }
}

/// The compiled variants, indexed by a particle's flags; Uniform is only ever set without Rep
/// and Walls.
template <std::size_t F>
constexpr PairKernel variant() {
    constexpr bool wrap = F & kWrap, rep = F & kRep, walls = F & kWalls, shift = F & kShift;
    return &pairRun<wrap, rep, walls, (F & kUniform) != 0 && !rep && !walls, shift>;
}
template <std::size_t... F>
constexpr std::array<PairKernel, sizeof...(F)> variantTable(std::index_sequence<F...>) {
    return {variant<F>()...};
}

/// The pressure (sph/eos.hpp, Eos::pressure) of lanes [i, i + Lanes(d)): rho and rho0 in.
template <class D>
hn::Vec<D> eosPressure(D d, const Eos& eos, hn::Vec<D> rho, hn::Vec<D> rho0) {
    const auto c2 = hn::Set(d, eos.c * eos.c), pb = hn::Set(d, eos.background);
    if (eos.kind == EosKind::Linear) return hn::MulAdd(c2, hn::Sub(rho, rho0), pb);
    const auto s = hn::Div(rho, rho0);
    const auto s2 = hn::Mul(s, s);
    const auto s3 = hn::Mul(s2, s);
    return hn::MulAdd(hn::Div(hn::Mul(rho0, c2), hn::Set(d, 7.0)), hn::Sub(hn::Mul(hn::Mul(s3, s3), s), hn::Set(d, 1.0)), pb);
}

/// Whether the lanes [i, i + Lanes(d)) are walls.
template <class D>
hn::Mask<D> wallLanes(D d, const std::int32_t* phase, std::size_t i) {
    const hn::Rebind<std::int32_t, D> d32;
    const hn::Rebind<std::int64_t, D> d64;
    return hn::RebindMask(d, hn::Eq(hn::PromoteTo(d64, hn::LoadU(d32, phase + i)), hn::Set(d64, kWall)));
}

/// The per-particle passes over [i, i + Lanes(d)).
template <class D>
void pressureLanes(D d, const ParticleArrays& a, const Eos& eos, std::size_t i) {
    const auto p = eosPressure(d, eos, hn::LoadU(d, a.rho + i), hn::LoadU(d, a.rho0 + i));
    hn::StoreU(hn::IfThenElse(wallLanes(d, a.phase, i), hn::LoadU(d, a.p + i), p), d, a.p + i);
}
template <class D>
void prepareLanes(D d, const ParticleArrays& a, const Eos& eos, const PhaseTable<D>& gx, const PhaseTable<D>& gy,
                  bool withPressure, std::size_t i) {
    if (withPressure) pressureLanes(d, a, eos, i);
    const hn::Rebind<std::int32_t, D> d32;
    const hn::Rebind<std::int64_t, D> d64;
    const auto phase = hn::PromoteTo(d64, hn::LoadU(d32, a.phase + i));
    const auto ir = hn::Div(hn::Set(d, 1.0), hn::LoadU(d, a.rho + i));
    hn::StoreU(ir, d, a.ir + i);
    hn::StoreU(hn::Mul(hn::Mul(hn::LoadU(d, a.p + i), ir), ir), d, a.pr + i);
    hn::StoreU(hn::Mul(hn::Mul(hn::LoadU(d, a.mu + i), ir), hn::Set(d, a.viscous)), d, a.muIr + i);
    hn::StoreU(hn::Zero(d), d, a.drho + i);
    hn::StoreU(gx(d, phase), d, a.ax + i);
    hn::StoreU(gy(d, phase), d, a.ay + i);
}

/// Whole vectors, then the last particles one lane at a time (the same operations, so the same
/// results as in a vector: a particle's values do not depend on where a range starts).
template <class Lanes>
void overRange(std::size_t begin, std::size_t end, Lanes&& lanes) {
    const DReal d;
    const hn::CappedTag<Real, 1> d1;
    constexpr std::size_t kN = hn::MaxLanes(DReal());
    std::size_t i = begin;
    for (; i + kN <= end; i += kN) lanes(d, i);
    for (; i < end; ++i) lanes(d1, i);
}

void pressure(const ParticleArrays& a, const Eos& eos, std::size_t begin, std::size_t end) {
    overRange(begin, end, [&](auto d, std::size_t i) { pressureLanes(d, a, eos, i); });
}

void prepare(const ParticleArrays& a, const Eos& eos, const std::array<Real, kPhaseCount>& gx,
             const std::array<Real, kPhaseCount>& gy, bool withPressure, std::size_t begin, std::size_t end) {
    const DReal d;
    const hn::CappedTag<Real, 1> d1;
    const PhaseTable<DReal> tx(d, gx), ty(d, gy);
    const PhaseTable<hn::CappedTag<Real, 1>> tx1(d1, gx), ty1(d1, gy);
    constexpr std::size_t kN = hn::MaxLanes(DReal());
    std::size_t i = begin;
    for (; i + kN <= end; i += kN) prepareLanes(d, a, eos, tx, ty, withPressure, i);
    for (; i < end; ++i) prepareLanes(d1, a, eos, tx1, ty1, withPressure, i);
}

const FluidKernels* targetKernels() {
    static const FluidKernels k{neighbor::HWY_NAMESPACE::kLayout, variantTable(std::make_index_sequence<kVariants>{}),
                                &pressure, &prepare};
    return &k;
}

}  // namespace rbcsph::sph::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace rbcsph::sph::kernels {
HWY_EXPORT(targetKernels);

const FluidKernels& fluidKernels(simd::Target t) { return *HWY_DISPATCH_TABLE(targetKernels)[simd::dispatchIndex(t)](); }
}  // namespace rbcsph::sph::kernels
#endif
