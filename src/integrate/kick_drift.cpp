#include "integrate/kick_drift.hpp"

namespace rbcsph::integrate {

namespace {
/// The loop of kick (dtKick) then drift (dtDrift; 0: none), on raw pointers so that it
/// vectorises. Walls have zero rates (FluidForces), but are skipped explicitly anyway.
void kickDriftLoop(ParticleSet& ps, const Box& box, Real dtKick, Real dtDrift, bool withDrift) {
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
    const Real xlo = box.xlo, xhi = box.xhi;
#pragma omp parallel for simd schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const Real k = phase[i] == wall ? 0.0 : dtKick;
        const Real u = vx[i] + k * ax[i], w = vy[i] + k * ay[i];
        vx[i] = u;
        vy[i] = w;
        rho[i] += k * drho[i];
        if (withDrift) {
            const Real xn = x[i] + dtDrift * u;
            x[i] = xn >= xlo && xn < xhi ? xn : box.wrapX(xn);
            y[i] += dtDrift * w;
        }
    }
}
}  // namespace

void kick(ParticleSet& ps, Real dt) { kickDriftLoop(ps, Box{}, dt, 0.0, false); }

void kickDrift(ParticleSet& ps, const Box& box, Real dtKick, Real dtDrift) {
    kickDriftLoop(ps, box, dtKick, dtDrift, true);
}

}  // namespace rbcsph::integrate
