#pragma once
/// \file The one SPH pair loop: continuity (paper eq. 8), pressure and Morris 1997 viscosity
/// (paper eq. 9), and the Monaghan 1994 repulsion between the phase pairs a case wires up.
///
///   drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij
///   dv_i/dt   = - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij
///               + sum_j m_j mu_ij (r_ij . grad_i W_ij) / (rho_i rho_j (r_ij^2 + 0.01 h^2)) (v_i - v_j)
///               + sum_j [repulsion wired for (phase_i, phase_j)]
/// mu_ij = 4 mu_i mu_j / (mu_i + mu_j), the interface viscosity (viscosity_morris1997.hpp; Morris'
/// mu_i + mu_j for equal viscosities). Wall particles j enter with their Adami 2012 pressure and density, their prescribed velocity
/// in the continuity equation and their extrapolated velocity (wvx, wvy) in the viscous term.
/// Only non-wall particles are updated. Over a StripList each pair is visited once (Newton's third
/// law: i's share summed in registers, j's added to memory) in an order fixed by the list, so
/// results do not depend on the thread count; over a CellList (the reference) each i sums its
/// own neighbours.
#include <array>
#include <vector>

#include "core/particles.hpp"
#include "neighbor/cell_list.hpp"
#include "neighbor/strip_list.hpp"
#include "sph/eos.hpp"
#include "sph/kernel.hpp"
#include "sph/repulsion_monaghan1994.hpp"

namespace rbcsph::sph {

/// The constants of the pair terms. The materials' own constants (rho0, mu) are columns of the
/// particle table (ParticleSet::rho0, mu), so every particle can have its own.
struct FluidParams {
    Real h = 0;            ///< smoothing length (m); support 2h
    Eos eos{};
    Real etaFactor = 0.01; ///< eta^2 = etaFactor h^2 in the viscous denominator (Morris 1997)
    /// The pair loop's viscous term (issue 14): false when an implicit step takes it
    /// (sph/viscous_operator.hpp), so the loop leaves it out (its mu/rho and mu_i are zeroed).
    bool viscousTerm = true;
    /// repulsion[a][b]: how a particle of phase a is pushed away from particles of phase b
    /// (strength 0: no repulsion). Keep it symmetric for momentum conservation.
    std::array<std::array<RepulsionMonaghan1994, kPhaseCount>, kPhaseCount> repulsion{};
    /// Set the repulsion between phases a and b, both ways, as the same acceleration law.
    void setRepulsion(Phase a, Phase b, RepulsionMonaghan1994 r) {
        repulsion[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = r;
        repulsion[static_cast<std::size_t>(b)][static_cast<std::size_t>(a)] = r;
    }
    /// Set it between phases of different particle masses (kg/m) so that the pair force is
    /// equal and opposite (momentum conserved): a on side a is D 2 m_b/(m_a + m_b) (...), and
    /// the other way round; for equal masses this is setRepulsion.
    void setRepulsionConservingMomentum(Phase a, Phase b, RepulsionMonaghan1994 r, Real massA, Real massB) {
        RepulsionMonaghan1994 ra = r, rb = r;
        ra.strength = r.strength * 2 * massB / (massA + massB);
        rb.strength = r.strength * 2 * massA / (massA + massB);
        repulsion[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = ra;
        repulsion[static_cast<std::size_t>(b)][static_cast<std::size_t>(a)] = rb;
    }};

class FluidForces {
public:
    explicit FluidForces(FluidParams params);

    const FluidParams& params() const noexcept { return params_; }
    const CubicSpline2D& kernel() const noexcept { return kernel_; }

    /// p from the EOS (with each particle's rho0) for every non-wall particle.
    void computePressure(ParticleSet& ps) const;
    /// Overwrite drho, ax, ay of every non-wall particle with the pair sums (walls: zero).
    /// Precondition: pressures are current, the cell list was built on the current positions
    /// with cutoff >= 2h.
    void computeRates(ParticleSet& ps, const neighbor::CellList& cells);
    /// The same sums over a StripList's half list (the Simulation's path), plus the body-force
    /// acceleration per phase (m/s^2) on non-wall particles: per-particle quantities once, then
    /// a branch-free loop over the list's 8-lane batches (AVX-512 where the build has it: square root
    /// and divisions by hardware estimates refined by two Newton steps, i.e. to round-off),
    /// each pair once. Precondition: the list is valid for the current positions (no particle
    /// moved more than skin/2 since its build) with cutoff >= 2h.
    void computeRates(ParticleSet& ps, const neighbor::StripList& list,
                      const std::array<Vec2, kPhaseCount>& bodyForce = {});
    /// Run the scalar pair loop even where the build has the vector one (tests, benchmarks).
    void useScalarPairLoop(bool on) noexcept { scalarPairLoop_ = on; }

private:
    /// What depends only on the list (and the phases): pairFlags_, blockWork_.
    void refreshListCache(const ParticleSet& ps, const neighbor::StripList& list);

    FluidParams params_;
    CubicSpline2D kernel_;
    std::vector<Real> pOverRho2_, invRho_;
    std::vector<Real> muIr_;  // the StripList path: mu/rho per particle
    // Per particle, per list build: which variant of the pair loop its candidates need.
    static constexpr std::uint8_t kWrap = 1, kRep = 2, kWalls = 4, kUniform = 8;
    std::vector<std::uint8_t> pairFlags_;
    // Per block of the list: its batches + 1, the work the threads share out.
    std::vector<std::size_t> blockWork_;
    std::uint64_t flagsGeneration_ = ~std::uint64_t{0};
    bool scalarPairLoop_ = false;
};

}  // namespace rbcsph::sph
