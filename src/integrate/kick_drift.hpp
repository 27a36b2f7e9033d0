#pragma once
/// \file Symplectic kick-drift-kick (velocity Verlet) pieces, applied by Simulation::step:
///   v^{n+1/2} = v^n + dt/2 a^n,  rho^{n+1/2} = rho^n + dt/2 drho^n      (kick, fluid only)
///   x^{n+1}   = x^n + dt v^{n+1/2}                                       (drift, all particles;
///                                                                         walls move at their
///                                                                         prescribed velocity)
///   forces at x^{n+1}, then v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}, likewise rho.
#include <array>
#include <cstddef>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "simd/target.hpp"

namespace rbcsph::integrate {

/// What a quick screen of the state accepts (Simulation's guards give the bounds, and run their
/// exact checks when the screen fails): x and y inside [xlo, xhi) x [ylo, yhi], rho within
/// [lo, hi] x rho0 of the particle's material, and x, y, v, a finite. The screen itself is
/// part of the vector kernels (integrate/kick_drift.cpp, `screenLanes`): per particle a sum of
/// separate terms, 0 if it passes, > 0 or NaN if not ((z - z) is 0 for a finite z and NaN for
/// NaN or Inf; a bound not met adds 1), so that a sum over the particles is 0 when all pass.
struct StateScreen {
    Real xlo = 0, xhi = 0, ylo = 0, yhi = 0;
    Real lo = 0, hi = 0;  ///< density band as fractions of rho0
};
/// The kick: v += dt a and rho += dt drho for every non-wall particle; then screen every
/// particle in the same pass (no second sweep over the arrays): true if all pass.
bool kickAndScreen(ParticleSet& ps, Real dt, const StateScreen& screen, simd::Target target = 0);
/// The screen alone (no kick): true if every particle passes.
bool passesScreen(const ParticleSet& ps, const StateScreen& screen, simd::Target target = 0);
/// The kick (dtKick), then x += dtDrift v for every particle with x wrapped into the periodic box,
/// in one pass; wall particles move with their prescribed velocity only if `wallsMove` (plates
/// that slide along themselves; walls of any shape stay in place and carry their surface
/// velocity as v, for the wall terms alone). Returns the largest squared displacement |r - r0|^2 (minimum image along x)
/// from the positions (x0, y0) (a neighbour list's build positions, one per particle), or 0
/// when x0 is null: the list's rebuild test without a second sweep. A NaN displacement does
/// not count (the guards catch it). `target`: the SIMD target of the vector kernels (0: the
/// process-wide choice, simd::chosenTarget()).
Real kickDrift(ParticleSet& ps, const Box& box, Real dtKick, Real dtDrift, const Real* x0 = nullptr,
               const Real* y0 = nullptr, bool wallsMove = true, simd::Target target = 0);

/// The same passes over particles [begin, end) alone, with no threads of their own: the pieces
/// that Simulation::step shares out inside its parallel region (simd/chunks.hpp). kickDrift's
/// piece returns its largest squared displacement, the screens their sum of rejects (0: all
/// pass). `target` must be resolved (not 0).
struct KickDriftStep {
    const Box* box;
    Real dtKick, dtDrift;
    const Real *x0, *y0;  ///< build positions of the list, or null (no displacement measured)
    bool wallsMove;
};
Real kickDriftRange(ParticleSet& ps, const KickDriftStep& step, std::size_t begin, std::size_t end,
                    simd::Target target);
Real kickAndScreenRange(ParticleSet& ps, Real dt, const StateScreen& screen, std::size_t begin, std::size_t end,
                        simd::Target target);
Real screenRange(const ParticleSet& ps, const StateScreen& screen, std::size_t begin, std::size_t end,
                 simd::Target target);

}  // namespace rbcsph::integrate
