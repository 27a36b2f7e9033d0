#include "sph/fluid_forces.hpp"

#include "core/error.hpp"

namespace rbcsph::sph {

void FluidForces::computePressure(ParticleSet& ps) const {
    const std::size_t n = ps.size();
    const Eos eos = params_.eos;
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const auto ph = static_cast<std::size_t>(ps.phase[i]);
        if (ph != static_cast<std::size_t>(Phase::Wall)) ps.p[i] = eos.pressure(ps.rho[i], params_.phases.rho0[ph]);
    }
}

void FluidForces::computeRates(ParticleSet& ps, const neighbor::CellList& cells) {
    RBCSPH_CHECK_GE(cells.cutoff(), kernel_.support() * (1.0 - 1e-12));
    const std::size_t n = ps.size();
    pOverRho2_.resize(n);
    invRho_.resize(n);
    mu_.resize(n);
    // Once per particle: p/rho^2, 1/rho, mu (STYLE: EOS and 1/rho once per particle).
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const Real ir = 1.0 / ps.rho[i];
        invRho_[i] = ir;
        pOverRho2_[i] = ps.p[i] * ir * ir;
        mu_[i] = params_.phases.mu[static_cast<std::size_t>(ps.phase[i])];
    }
    const Real* x = ps.x.data();
    const Real* y = ps.y.data();
    const Real* vx = ps.vx.data();
    const Real* vy = ps.vy.data();
    const Real* wvx = ps.wvx.data();
    const Real* wvy = ps.wvy.data();
    const Real* m = ps.mass.data();
    const std::int32_t* phase = ps.phase.data();
    const Real eta2 = params_.etaFactor * params_.h * params_.h;
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    const CubicSpline2D kern = kernel_;
    const auto repulsion = params_.repulsion;

#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        if (phase[i] == wall) { ps.drho[i] = 0; ps.ax[i] = 0; ps.ay[i] = 0; continue; }
        const Real vxi = vx[i], vyi = vy[i];
        const Real pri = pOverRho2_[i], iri = invRho_[i], mui = mu_[i];
        const auto& repRow = repulsion[static_cast<std::size_t>(phase[i])];
        Real drho = 0, axi = 0, ayi = 0;
        cells.forEachNeighbor(i, x, y, [&](std::uint32_t j, Real dx, Real dy, Real r2) {
            const Real r = std::sqrt(r2);
            const Real F = kern.gradFactor(r);  // grad_i W = F (dx, dy)
            const Real mj = m[j];
            const bool jw = phase[j] == wall;
            // Continuity: wall j moves with its prescribed velocity.
            const Real dvx = vxi - vx[j], dvy = vyi - vy[j];
            drho += mj * F * (dvx * dx + dvy * dy);
            // Pressure.
            const Real pterm = -mj * (pri + pOverRho2_[j]) * F;
            // Viscosity (Morris 1997): r_ij . grad W = F r^2; wall j uses its extrapolated velocity.
            const Real dvxv = jw ? vxi - wvx[j] : dvx;
            const Real dvyv = jw ? vyi - wvy[j] : dvy;
            const Real visc = mj * (mui + mu_[j]) * F * r2 * iri * invRho_[j] / (r2 + eta2);
            axi += pterm * dx + visc * dvxv;
            ayi += pterm * dy + visc * dvyv;
            const RepulsionMonaghan1994& rep = repRow[static_cast<std::size_t>(phase[j])];
            if (rep.strength > 0) {
                const Real g = rep.factor(r2);
                axi += g * dx;
                ayi += g * dy;
            }
        });
        ps.drho[i] = drho;
        ps.ax[i] = axi;
        ps.ay[i] = ayi;
    }
}

}  // namespace rbcsph::sph
