#include "integrate/kick_drift.hpp"

#include <algorithm>
#include <cmath>

namespace rbcsph::integrate {

namespace {
/// The loop of kick (dtKick), drift (dtDrift) and, if Disp, the largest squared displacement
/// from (x0, y0); on raw pointers so that it vectorises. Walls have zero rates (FluidForces),
/// but are skipped explicitly anyway.
template <bool Disp>
Real kickDriftLoop(ParticleSet& ps, const Box& box, Real dtKick, Real dtDrift, const Real* __restrict x0,
                   const Real* __restrict y0) {
    const std::size_t n = ps.size();
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    Real* __restrict x = ps.x.data();
    Real* __restrict y = ps.y.data();
    Real* __restrict vx = ps.vx.data();
    Real* __restrict vy = ps.vy.data();
    Real* __restrict rho = ps.rho.data();
    const Real* __restrict ax = ps.ax.data();
    const Real* __restrict ay = ps.ay.data();
    const Real* __restrict drho = ps.drho.data();
    const std::int32_t* __restrict phase = ps.phase.data();
    const Box bx = box;
    const Real lx = box.lx(), invLx = Disp ? 1.0 / box.lx() : 0.0;
    Real worst = 0;
#pragma omp parallel for simd schedule(static) reduction(max : worst) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const Real k = phase[i] == wall ? 0.0 : dtKick;
        const Real u = vx[i] + k * ax[i], w = vy[i] + k * ay[i];
        vx[i] = u;
        vy[i] = w;
        rho[i] += k * drho[i];
        const Real xn = bx.wrapXOnce(x[i] + dtDrift * u), yn = y[i] + dtDrift * w;
        x[i] = xn;
        y[i] = yn;
        if constexpr (Disp) {
            Real dx = xn - x0[i];
            dx -= lx * std::nearbyint(dx * invLx);
            const Real dy = yn - y0[i];
            worst = std::max(worst, dx * dx + dy * dy);
        }
    }
    return worst;
}
}  // namespace

bool kickAndScreen(ParticleSet& ps, Real dt, const StateScreen& screen) {
    const std::size_t n = ps.size();
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    const Real* __restrict x = ps.x.data();
    const Real* __restrict y = ps.y.data();
    Real* __restrict vx = ps.vx.data();
    Real* __restrict vy = ps.vy.data();
    Real* __restrict rho = ps.rho.data();
    const Real* __restrict ax = ps.ax.data();
    const Real* __restrict ay = ps.ay.data();
    const Real* __restrict drho = ps.drho.data();
    const std::int32_t* __restrict phase = ps.phase.data();
    const StateScreen sc = screen;
    // One reduction (a Real): 0 if every particle passes, > 0 or NaN otherwise.
    Real bad = 0;
#pragma omp parallel for simd schedule(static) reduction(+ : bad) firstprivate(sc) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const Real k = phase[i] == wall ? 0.0 : dt;
        const Real u = vx[i] + k * ax[i], w = vy[i] + k * ay[i], r = rho[i] + k * drho[i];
        vx[i] = u;
        vy[i] = w;
        rho[i] = r;
        // z - z is 0 for finite z and NaN for NaN or Inf, so the sum is NaN if any value is.
        bad += (x[i] - x[i]) + (y[i] - y[i]) + (u - u) + (w - w) + (ax[i] - ax[i]) + (ay[i] - ay[i]) +
               sc.rejects(x[i], y[i], r, phase[i]);
    }
    return bad == 0;
}

Real kickDrift(ParticleSet& ps, const Box& box, Real dtKick, Real dtDrift, const Real* x0, const Real* y0) {
    if (x0 != nullptr && y0 != nullptr) return kickDriftLoop<true>(ps, box, dtKick, dtDrift, x0, y0);
    return kickDriftLoop<false>(ps, box, dtKick, dtDrift, nullptr, nullptr);
}

}  // namespace rbcsph::integrate
