#pragma once
/// \file Time-step limits for weakly compressible SPH (Morris, Fox & Zhu 1997; REFERENCES.md
/// section 2) and the Morris 1997 sound-speed criterion.
#include <string>

#include "core/types.hpp"

namespace rbcsph::integrate {

struct TimeStepLimits {
    Real cfl = 0;      ///< 0.25 h / c                 (s)
    Real viscous = 0;  ///< 0.125 h^2 / nu_max         (s)
    Real force = 0;    ///< 0.25 sqrt(h / |a|_max)     (s); infinite when |a|_max = 0
    /// The viscous term is integrated implicitly (issue 14): its limit is reported but does not
    /// bound the step.
    bool viscousImplicit = false;
    /// The smallest limit that bounds the step.
    Real smallest() const noexcept;
    /// "cfl", "viscous" or "force": which limit is the smallest of those.
    std::string limiting() const;
};

/// h (m), c (m/s), nuMax = max mu/rho0 over phases (m^2/s), accelMax (m/s^2).
TimeStepLimits timeStepLimits(Real h, Real c, Real nuMax, Real accelMax);

/// Morris 1997: c^2 >= max(V^2/delta, nu V/(L delta), F L/delta) with delta = 0.01 (a 1 %
/// density variation). V: velocity scale (m/s), L: length scale (m), F: body force (m/s^2).
Real soundSpeedMorris1997(Real velocity, Real length, Real nu, Real bodyForce, Real delta = 0.01);

/// The pressure jump across a membrane (Pa) that a viscous flow loads (docs/equations.md
/// section 9): the flow's shear stress tau (Pa) acting over a cell of half-length a (m) puts a
/// tension T = tau a (N/m) in its membrane (the force balance of half the cell), and the
/// membrane carries T kappa across it where it is most curved (Laplace; kappa in 1/m).
Real membranePressureJump(Real stress, Real halfLength, Real curvature);

/// The sound speed (m/s) that keeps the density of a fluid of density rho (kg/m^3) within
/// delta of rho0 under a pressure difference dp (Pa) (linear EOS: dp = c^2 rho delta):
/// c = sqrt(dp / (rho delta)).
Real soundSpeedForPressure(Real pressure, Real density, Real delta = 0.01);

}  // namespace rbcsph::integrate
