#include "boundary/wall_adami2012.hpp"

namespace rbcsph::boundary {

namespace {
/// Shared by both neighbour structures: the wall loop over `Neighbours::forEachNeighbor`.
template <class Neighbours>
void updateWalls(ParticleSet& ps, const Neighbours& cells, const sph::FluidForces& fluid,
                 const std::array<Vec2, kPhaseCount>& bodyForce);
}  // namespace

void updateWallsAdami2012(ParticleSet& ps, const neighbor::CellList& cells, const sph::FluidForces& fluid,
                          const std::array<Vec2, kPhaseCount>& bodyForce) {
    updateWalls(ps, cells, fluid, bodyForce);
}

void updateWallsAdami2012(ParticleSet& ps, const neighbor::StripList& list, const sph::FluidForces& fluid,
                          const std::array<Vec2, kPhaseCount>& bodyForce) {
    updateWalls(ps, list, fluid, bodyForce);
}

namespace {
template <class Neighbours>
void updateWalls(ParticleSet& ps, const Neighbours& cells, const sph::FluidForces& fluid,
                 const std::array<Vec2, kPhaseCount>& bodyForce) {
    const std::size_t n = ps.size();
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    const auto& kern = fluid.kernel();
    const auto& eos = fluid.params().eos;
    const Real rho0w = fluid.params().phases.rho0[static_cast<std::size_t>(Phase::Wall)];
    const Real* x = ps.x.data();
    const Real* y = ps.y.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t w = 0; w < n; ++w) {
        if (ps.phase[w] != wall) continue;
        Real sw = 0, svx = 0, svy = 0, sp = 0;
        cells.forEachNeighbor(w, x, y, [&](std::uint32_t f, Real dx, Real dy, Real r2) {
            if (ps.phase[f] == wall) return;
            const Real W = kern.value(std::sqrt(r2));
            const Vec2 g = bodyForce[static_cast<std::size_t>(ps.phase[f])];
            sw += W;
            svx += ps.vx[f] * W;
            svy += ps.vy[f] * W;
            sp += (ps.p[f] + ps.rho[f] * (g.x * dx + g.y * dy)) * W;  // (dx, dy) = r_w - r_f
        });
        if (sw > 0) {
            const Real pw = sp / sw;
            ps.p[w] = pw;
            ps.rho[w] = eos.density(pw, rho0w);
            ps.wvx[w] = 2.0 * ps.vx[w] - svx / sw;
            ps.wvy[w] = 2.0 * ps.vy[w] - svy / sw;
        } else {
            ps.p[w] = eos.background;
            ps.rho[w] = rho0w;
            ps.wvx[w] = ps.vx[w];
            ps.wvy[w] = ps.vy[w];
        }
    }
}

}  // namespace

}  // namespace rbcsph::boundary
