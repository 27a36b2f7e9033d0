#pragma once
/// \file No-slip walls of particle layers, Adami, Hu & Adams (2012), J. Comput. Phys. 231, 7057.
///
/// For each wall particle w, from the fluid particles f in its support (REFERENCES.md section 2):
///   p_w   = (sum_f p_f W_wf + sum_f rho_f (g_f - a_w) . r_wf W_wf) / sum_f W_wf   (r_wf = r_w - r_f)
///   rho_w = EOS^-1(p_w) with the wall's reference density
///   v~_w  = 2 v_w - sum_f v_f W_wf / sum_f W_wf      (used only in the viscous term)
/// g_f is the body-force acceleration acting on f; walls move at constant prescribed velocity
/// (a_w = 0). A wall particle with no fluid in reach keeps p = p_b, rho = rho0, v~ = v_w.
#include <array>

#include "core/particles.hpp"
#include "neighbor/cell_list.hpp"
#include "sph/fluid_forces.hpp"

namespace rbcsph::boundary {

/// Update p, rho, wvx, wvy of every wall particle. Fluid pressures must be current.
void updateWallsAdami2012(ParticleSet& ps, const neighbor::CellList& cells, const sph::FluidForces& fluid,
                          const std::array<Vec2, kPhaseCount>& bodyForce);
/// The same over a StripList valid for the current positions.
void updateWallsAdami2012(ParticleSet& ps, const neighbor::StripList& list, const sph::FluidForces& fluid,
                          const std::array<Vec2, kPhaseCount>& bodyForce);

}  // namespace rbcsph::boundary
