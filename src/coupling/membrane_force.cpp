#include "coupling/membrane_force.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace rbcsph::coupling {

Real membraneStiffnessMax(const membrane::MembraneParams& p, std::size_t n) noexcept {
    return 4 * (p.kl + p.kb) / (p.l0 * p.l0) + p.ks * static_cast<Real>(n) * p.l0 * p.l0 / (p.se * p.se);
}

MembraneForce::MembraneForce(membrane::MembraneParams params, std::int64_t firstId, std::size_t n)
    : params_(params), firstId_(firstId), n_(n), ring_(n), forces_(n) {
    RBCSPH_CHECK_GE(n, std::size_t{3});
}

void MembraneForce::addForces(const ForceContext& ctx) {
    gatherRing(ctx.particles, ctx.box, ctx.indexOfId, firstId_, n_, ring_);
    std::fill(forces_.begin(), forces_.end(), Vec2{});
    energies_ = membrane::addForces(ring_, params_, forces_);
    clampedTotal_ += energies_.clampedAngles;
    auto& ps = ctx.particles;
    for (std::size_t k = 0; k < n_; ++k) {
        const std::uint32_t i = ctx.indexOfId[static_cast<std::size_t>(firstId_) + k];
        ps.ax[i] += forces_[k].x / ps.mass[i];
        ps.ay[i] += forces_[k].y / ps.mass[i];
    }
}

Real MembraneForce::stableTimeStep(const ParticleSet& ps) const {
    Real mmin = std::numeric_limits<Real>::infinity();
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.phaseOf(i) == Phase::Membrane) mmin = std::min(mmin, ps.mass[i]);
    const Real omega = std::sqrt(membraneStiffnessMax(params_, n_) / mmin);
    return 0.5 / omega;
}

}  // namespace rbcsph::coupling
