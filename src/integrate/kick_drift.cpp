#include "integrate/kick_drift.hpp"

namespace rbcsph::integrate {

void kick(ParticleSet& ps, Real dt) {
    const std::size_t n = ps.size();
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        if (ps.phase[i] == wall) continue;
        ps.vx[i] += dt * ps.ax[i];
        ps.vy[i] += dt * ps.ay[i];
        ps.rho[i] += dt * ps.drho[i];
    }
}

void drift(ParticleSet& ps, const Box& box, Real dt) {
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        ps.x[i] = box.wrapX(ps.x[i] + dt * ps.vx[i]);
        ps.y[i] += dt * ps.vy[i];
    }
}

}  // namespace rbcsph::integrate
