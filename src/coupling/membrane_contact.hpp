#pragma once
/// \file Contact between cells: a short-range repulsion between membrane particles of
/// different cells (the paper's Lennard-Jones-type barrier, Monaghan 1994, as between fluid and
/// membrane), so that two membranes never cross. A force term over the membrane particles
/// alone, with a bin grid of its own: the SPH pair loop does not know cells.
///
/// The pair sums are made in id order (each pair once, the lower id first), whatever the
/// particles' order in memory or the thread count, so the result is reorder- and
/// thread-independent bit for bit.
#include <cstdint>
#include <vector>

#include "core/force_term.hpp"
#include "sph/repulsion_monaghan1994.hpp"

namespace rbcsph::coupling {

class MembraneContact final : public ForceTerm {
public:
    /// One cell's membrane: the particles with ids [firstId, firstId + n).
    struct Ring {
        std::int64_t firstId = 0;
        std::size_t n = 0;
    };
    /// `law`: the acceleration law between two membrane particles of equal mass (its r0 the
    /// contact distance, m); between unequal masses m_a, m_b it is weighted by 2 m_b/(m_a + m_b)
    /// so that each pair's forces are equal and opposite (as FluidParams::setRepulsionConservingMomentum).
    MembraneContact(std::vector<Ring> rings, sph::RepulsionMonaghan1994 law);

    std::string_view name() const override { return "contact"; }
    void accelerations(const ForceContext& ctx, std::vector<AddedAcceleration>& out) override;
    /// The repulsion sets no limit of its own (the fluid-membrane repulsion of the same
    /// strength is covered by the fluid's limits).
    Real stableTimeStep(const ParticleSet& ps) const override;

    /// Pairs of membrane particles of different cells within r0 at the last evaluation.
    std::size_t contacts() const noexcept { return contacts_; }
    const sph::RepulsionMonaghan1994& law() const noexcept { return law_; }

private:
    std::vector<Ring> rings_;
    sph::RepulsionMonaghan1994 law_;
    std::vector<std::int32_t> cellOf_;  ///< per membrane slot (id order over the rings)
    std::vector<std::int64_t> idOf_;
    // Scratch, per evaluation.
    std::vector<Vec2> pos_, acc_;
    std::vector<Real> mass_;
    struct Bin {
        std::int32_t x, y;
    };
    std::vector<Bin> bin_;  ///< per membrane slot: its bin along x and y
    std::vector<std::uint32_t> binStart_, binned_;
    std::size_t contacts_ = 0;
};

}  // namespace rbcsph::coupling
