#pragma once
/// \file The membranes as a force on SPH particles (paper section 2.2: "f ... the external force
/// acting on the ... RBC particles, obtained from equation (5)"). The membrane particles are SPH
/// particles (phase Membrane, own density and viscosity); this term adds the spring-network force
/// F_i = -dE/dr_i of eqs. 1-4 as an acceleration F_i / m_i (N/m over kg/m = m/s^2), for every
/// cell's membrane in one pass (issue 13): the rings' positions gathered once into one flat
/// array (ring after ring), each ring's forces evaluated on its slice with its own parameters,
/// and the accelerations scattered once.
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

class MembraneForces final : public ForceTerm {
public:
    /// One cell's membrane: the particles with ids [firstId, firstId + n), in ring order, and
    /// its constants (a cell's stiffness_scale is already in them).
    struct Ring {
        membrane::MembraneParams params;
        std::int64_t firstId = 0;
        std::size_t n = 0;
    };
    /// The rings must not share particles (each particle gets one ring's force); n >= 3 each.
    explicit MembraneForces(std::vector<Ring> rings);

    std::string_view name() const override { return "membrane"; }
    /// Each ring's arithmetic is that of membrane::addForces on its ring alone, so the result
    /// does not depend on the other rings (nor on their order).
    void accelerations(const ForceContext& ctx, std::vector<AddedAcceleration>& out) override;
    /// Leapfrog on the stiffest membrane mode: dt <= 0.5 / omega_max, omega_max^2 =
    /// membraneStiffnessMax / m (a quarter of the 2/omega stability bound), m the lightest
    /// membrane particle; the smallest over the rings (s).
    Real stableTimeStep(const ParticleSet& ps) const override;
    /// That limit for ring k alone (the same lightest membrane particle).
    Real stableTimeStep(const ParticleSet& ps, std::size_t k) const;

    std::size_t ringCount() const noexcept { return rings_.size(); }
    const Ring& ring(std::size_t k) const { return rings_.at(k); }
    const membrane::MembraneParams& params(std::size_t k) const { return rings_.at(k).params; }
    /// Ring k's energies at the last force evaluation (J/m).
    const membrane::Energies& energies(std::size_t k) const { return energies_.at(k); }
    /// Ring k's bend angles clamped by the hairpin guard (1 + cos theta < 1e-8), summed over
    /// every force evaluation of the run so far (reported in summary.json; 0 in a healthy run).
    long long clampedAnglesTotal(std::size_t k) const { return clamped_.at(k); }
    void setClampedAnglesTotal(std::size_t k, long long n) { clamped_.at(k) = n; }  ///< on resume

private:
    std::vector<Ring> rings_;
    std::vector<std::size_t> start_;  ///< ring k's slots in the flat arrays: [start_[k], start_[k + 1])
    // Per slot, rebuilt at each evaluation: the particle's index, its position (each ring
    // unwrapped from its first particle) and the ring force on it (N/m).
    std::vector<std::uint32_t> index_;
    std::vector<Vec2> pos_, force_;
    std::vector<membrane::Energies> energies_;
    std::vector<long long> clamped_;
};

}  // namespace rbcsph::coupling
