#pragma once
/// \file The membrane as a force on SPH particles (paper section 2.2: "f ... the external force
/// acting on the ... RBC particles, obtained from equation (5)"). The membrane particles are SPH
/// particles (phase Membrane, own density and viscosity); this term adds the spring-network force
/// F_i = -dE/dr_i of eqs. 1-4 as an acceleration F_i / m_i (N/m over kg/m = m/s^2).
///
/// The coupling module is the only one that sees both fluid particles and the membrane model.
#include <cstdint>
#include <span>
#include <vector>

#include "core/force_term.hpp"
#include "membrane/membrane_params.hpp"
#include "membrane/ring_energy.hpp"

namespace rbcsph::coupling {

/// Largest eigenvalue of the membrane's stiffness per particle (N/m^2 per unit depth):
/// 4 (Kl + Kb)/l0^2 (zig-zag of stretching and bending) + Ks N l0^2 / se^2 (area mode), as in
/// membrane::timeScales (docs/membrane.md).
Real membraneStiffnessMax(const membrane::MembraneParams& p, std::size_t n) noexcept;

class MembraneForce final : public ForceTerm {
public:
    /// The ring is the particles with ids [firstId, firstId + n), in ring order.
    MembraneForce(membrane::MembraneParams params, std::int64_t firstId, std::size_t n);

    std::string_view name() const override { return "membrane"; }
    void addForces(const ForceContext& ctx) override;
    /// Leapfrog on the stiffest membrane mode: dt <= 0.5 / omega_max, omega_max^2 =
    /// membraneStiffnessMax / m (a quarter of the 2/omega stability bound).
    Real stableTimeStep(const ParticleSet& ps) const override;

    /// Energies at the last force evaluation (J/m).
    const membrane::Energies& energies() const noexcept { return energies_; }
    /// Bend angles clamped by the hairpin guard (1 + cos theta < 1e-8), summed over every force
    /// evaluation of the run so far (reported in summary.json; 0 in a healthy run).
    long long clampedAnglesTotal() const noexcept { return clampedTotal_; }
    void setClampedAnglesTotal(long long n) noexcept { clampedTotal_ = n; }  ///< on resume
    const membrane::MembraneParams& params() const noexcept { return params_; }
    std::int64_t firstId() const noexcept { return firstId_; }
    std::size_t size() const noexcept { return n_; }

private:
    membrane::MembraneParams params_;
    std::int64_t firstId_;
    std::size_t n_;
    std::vector<Vec2> ring_, forces_;
    membrane::Energies energies_{};
    long long clampedTotal_ = 0;
};

}  // namespace rbcsph::coupling
