#pragma once
/// \file Relaxation of the ring to its rest shape (paper section 2.1, Figure 3): a quasi-static
/// minimiser (NLopt L-BFGS, converged on the force norm) and dissipative dynamics in physical
/// time (friction from the fluid viscosity, backward Euler). The formula for the friction and
/// the choice of step are in docs/membrane.md.
#include <cstdint>
#include <span>
#include <vector>

#include "core/types.hpp"
#include "membrane/membrane_params.hpp"
#include "membrane/ring_energy.hpp"

namespace rbcsph::membrane {

/// Force scale used by the convergence tests, Kb/l0 (N/m): the bending force of a unit turning
/// angle on one particle. Bending is what shapes the cell (stretching and the area penalty only
/// enforce constraints), so the rest shape is converged when the residual is small on this scale.
Real forceScale(const MembraneParams& params) noexcept;

/// One point of the energy history: iteration number (minimiser) or time in s (dynamics).
struct EnergySample {
    Real at = 0;     ///< iteration (1) or time (s)
    Energies energies;
    Real maxForce = 0;  ///< max_i |F_i| (N/m)
};

struct RelaxResult {
    std::vector<Vec2> ring;   ///< final positions (m)
    Energies energies;        ///< at the final positions (J/m)
    Real maxForce = 0;        ///< max_i |F_i| at the end (N/m)
    Real rmsForce = 0;        ///< RMS |F_i| at the end (N/m)
    bool converged = false;   ///< maxForce <= tolerance * forceScale
    long long evaluations = 0;  ///< energy + force evaluations
    int restarts = 0;           ///< optimiser restarts (minimiser) / steps (dynamics)
    int unconvergedSolves = 0;  ///< implicit steps whose solve missed its tolerance (dynamics)
    std::vector<EnergySample> history;
};

struct MinimiseOptions {
    /// Stop when max_i |F_i| <= forceTolerance * forceScale(params) (1).
    Real forceTolerance = 1e-6;
    /// Limit on evaluations over all restarts.
    long long maxEvaluations = 400000;
    /// NLopt is restarted from its best point when it stops (round-off, ftol) before the force
    /// criterion is met, at most this many times.
    int maxRestarts = 50;
    /// Keep the energy history (one sample per evaluation that lowered the energy).
    bool recordHistory = true;
};

/// Minimise E (eq. 4) from `start` with NLopt LD_LBFGS until the force criterion holds.
RelaxResult minimiseEnergy(std::vector<Vec2> start, const MembraneParams& params,
                           const MinimiseOptions& options = {});

/// Friction coefficient of one membrane particle, per unit depth (Pa s = N s/m^2):
///   zeta = 4 mu q l0,  q = mode / r0.
/// A flat membrane between two fluids of viscosity mu relaxes an undulation of wavenumber q at
/// the rate kappa q^3 / (4 mu) (Seifert 1997); a local friction zeta_len dh/dt = -kappa q^4 h
/// gives the same rate when zeta_len = 4 mu q. The biconcave shape is the mode-2 deformation of
/// the ring (q = 2/r0), so that mode relaxes at its hydrodynamic rate; one particle carries the
/// length l0. See docs/membrane.md.
Real membraneFriction(Real viscosity, Real l0, Real r0, int mode = 2) noexcept;

/// Time scales of the overdamped ring (s), for the step choice and the report.
struct TimeScales {
    Real stiffest;  ///< zeta / lambda_max, lambda_max = 4 (Kl + Kb)/l0^2 + Ks N l0^2/se^2
    Real bending;   ///< mu r0^3 / kappa (REFERENCES.md section 1: 0.146 s for section 2.1)
};
TimeScales timeScales(const MembraneParams& params, int n, Real r0, Real viscosity,
                      Real friction) noexcept;

struct DynamicsOptions {
    Real friction = 0;   ///< zeta (Pa s), see membraneFriction; > 0
    Real timeEnd = 0;    ///< s; > 0
    /// The step starts at the stiffest time scale and grows by this factor per step (1) up to
    /// maxStep: the fast area/stretch transient is resolved and the slow bending phase is
    /// crossed in a few hundred steps.
    Real stepGrowth = 1.05;
    Real firstStep = 0;  ///< s; > 0
    Real maxStep = 0;    ///< s; >= firstStep
    /// Each implicit step is solved until the residual max_i |F_i - zeta (r_i - r_i^n)/dt| is
    /// <= forceTolerance * forceScale or <= relativeTolerance * max_i |F_i|.
    Real forceTolerance = 1e-6;
    Real relativeTolerance = 1e-6;
};

/// Overdamped dynamics zeta dr_i/dt = F_i integrated by backward Euler: each step is the
/// minimiser of E(r) + zeta/(2 dt) sum_i |r_i - r_i^n|^2 (unconditionally stable and energy
/// decreasing, so the step is set by accuracy, not by the stiff area and stretch terms). The
/// history holds one sample per step (time in s). `converged` refers to the end state.
RelaxResult relaxDynamics(std::vector<Vec2> start, const MembraneParams& params,
                          const DynamicsOptions& options, Real finalForceTolerance = 1e-6);

/// The first sample time after which the total energy stays within `fraction` of its final
/// value, |E(t) - E_end| <= fraction * |E_end| for all later samples (s or iterations). The
/// paper's "after about 0.15 s the energy does not change" (section 2.1, Figure 3).
Real settlingTime(std::span<const EnergySample> history, Real fraction) noexcept;

/// Evidence that a relaxed ring is a minimum and not a saddle: re-minimise after a random
/// displacement of every coordinate and compare the energies.
struct MinimumCheck {
    Real energyBefore = 0;   ///< J/m
    Real energyAfter = 0;    ///< J/m, after perturbation and re-minimisation
    Real relativeChange = 0; ///< (after - before)/before
    Real maxDisplacement = 0; ///< max_i |r_i(after) - r_i(before)| (m), rigid motion included
    bool converged = false;   ///< the re-minimisation met its force criterion
};
MinimumCheck checkMinimum(std::span<const Vec2> ring, const MembraneParams& params,
                          Real amplitude, std::uint64_t seed, const MinimiseOptions& options = {});

/// Default amplitude of the mode-2 symmetry break (1): the relative radial displacement
/// 1% of R0 at the start; a perfect circle stalls on the shrunken-circle saddle.
inline constexpr Real kDefaultMode2Amplitude = 0.01;

/// The rest shape for given parameters, computed on the fly (milliseconds to a second): a circle
/// of n particles and radius r0 with the mode-2 break, minimised; returned centred at the
/// origin with the major axis along x. Throws InternalError if the minimiser does not converge.
RelaxResult makeRestShape(const MembraneParams& params, int n, Real r0,
                          Real mode2Amplitude = kDefaultMode2Amplitude,
                          const MinimiseOptions& options = {});

}  // namespace rbcsph::membrane
