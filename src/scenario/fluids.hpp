#pragma once
/// \file The fluids of a scene beyond the plasma (issue 14): regions of other fluids, each a box
/// of the lattice whose fluid sites take its own density and viscosity (`[[region]]` tables),
/// and how the viscous term is stepped (`time.viscosity`, `time.viscosity_tolerance`,
/// `time.viscosity_max_iterations`). Every key of this part is read here (readFluidKeys), and
/// its materials are written on the particles here (applyFluids), from one call in buildScene.
#include <optional>
#include <string>
#include <vector>

#include "analysis/layered.hpp"
#include "core/particles.hpp"
#include "io/config.hpp"
#include "scenario/channel.hpp"
#include "sim/simulation.hpp"

namespace rbcsph::scenario {

/// One `[[region]]`: the fluid lattice sites with lo <= (x, y) < hi take this material.
struct RegionSpec {
    std::string shape = "box";  ///< the only shape so far
    Vec2 lo, hi;                ///< corners (m), inside [0, length] x [0, width]
    Real density = 0;           ///< kg/m^3, > 0
    Real viscosity = 0;         ///< Pa s, > 0
};

struct FluidsSpec {
    std::vector<RegionSpec> regions;
    std::string viscosity = "implicit";  ///< time.viscosity: "explicit" or "implicit"
    Real tolerance = 1e-5;               ///< time.viscosity_tolerance: relative residual of the solve
    int maxIterations = 500;             ///< time.viscosity_max_iterations
    bool implicit() const noexcept { return viscosity == "implicit"; }
};

/// Read the keys of this part (after the channel's, before unknown keys are refused).
void readFluidKeys(io::Config& cfg, const ChannelCase& ch, FluidsSpec& f);
/// Cross-key checks (after cfg.finish()): each region inside the channel, holding lattice
/// sites, overlapping no other. Throws UserError naming the region.
void checkFluidKeys(const io::Config& cfg, const ChannelCase& ch, const FluidsSpec& f);

/// The regions' materials on the fluid lattice sites inside them (rho0 = rho = density,
/// mu = viscosity, mass = density dx^2) and on the wall particles below or above a region
/// that touches a wall (walls carry the material of the fluid they bound); the viscous step
/// on `params`. Call on the channel's lattice, before the cells are placed.
void applyFluids(const FluidsSpec& f, const ChannelCase& ch, ParticleSet& ps, sim::SimulationParams& params);

/// The regions as layers across the channel (each spanning its whole length), with the plasma
/// filling the gaps, for the steady layered solution; nullopt if some region does not span it.
std::optional<analysis::LayeredChannel> layeredChannel(const FluidsSpec& f, const ChannelCase& ch);

/// The smallest and largest kinematic viscosity mu/rho0 over the plasma and the regions (m^2/s).
std::pair<Real, Real> kinematicViscosityRange(const FluidsSpec& f, const ChannelCase& ch);

}  // namespace rbcsph::scenario
