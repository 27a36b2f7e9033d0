#pragma once
/// \file Symplectic kick-drift-kick (velocity Verlet) pieces, applied by Simulation::step:
///   v^{n+1/2} = v^n + dt/2 a^n,  rho^{n+1/2} = rho^n + dt/2 drho^n      (kick, fluid only)
///   x^{n+1}   = x^n + dt v^{n+1/2}                                       (drift, all particles;
///                                                                         walls move at their
///                                                                         prescribed velocity)
///   forces at x^{n+1}, then v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}, likewise rho.
#include <array>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace rbcsph::integrate {

/// What a quick screen of the state accepts (Simulation's guards give the bounds, and run their
/// exact checks when the screen fails): x and y inside [xlo, xhi) x [ylo, yhi], rho within
/// [rhoLo, rhoHi] of the particle's phase, and x, y, v, a finite.
struct StateScreen {
    Real xlo = 0, xhi = 0, ylo = 0, yhi = 0;
    std::array<Real, kPhaseCount> rhoLo{}, rhoHi{};
    /// 0 if the particle passes, > 0 or NaN if not: x, y, v and a finite (z - z is 0 for a
    /// finite z and NaN for NaN or Inf), (x, y) inside, rho within the band of phase ph. A sum
    /// of separate terms and selects without indexed loads (`byPhase`): GCC 12 vectorises the
    /// loops calling it in this form, not with one chain of ands. Summed over the particles,
    /// 0 means all pass.
    Real rejects(Real x, Real y, Real vx, Real vy, Real ax, Real ay, Real rho, std::int32_t ph) const noexcept {
        const Real finite = (x - x) + (y - y) + (vx - vx) + (vy - vy) + (ax - ax) + (ay - ay);
        return finite + ((y >= ylo) & (y <= yhi) & (x >= xlo) & (x < xhi) ? 0.0 : 1.0) +
               (rho >= byPhase(rhoLo, ph) ? 0.0 : 1.0) + (rho <= byPhase(rhoHi, ph) ? 0.0 : 1.0);
    }
};
/// The kick: v += dt a and rho += dt drho for every non-wall particle; then screen every
/// particle in the same pass (no second sweep over the arrays): true if all pass.
bool kickAndScreen(ParticleSet& ps, Real dt, const StateScreen& screen);
/// The kick (dtKick), then x += dtDrift v for every particle with x wrapped into the periodic box,
/// in one pass. Returns the largest squared displacement |r - r0|^2 (minimum image along x)
/// from the positions (x0, y0) (a neighbour list's build positions, one per particle), or 0
/// when x0 is null: the list's rebuild test without a second sweep. A NaN displacement does
/// not count (the guards catch it).
Real kickDrift(ParticleSet& ps, const Box& box, Real dtKick, Real dtDrift, const Real* x0 = nullptr,
               const Real* y0 = nullptr);

}  // namespace rbcsph::integrate
