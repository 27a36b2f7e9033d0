#pragma once
/// \file A red blood cell in a channel (paper section 3): the membrane ring at its rest shape,
/// cytoplasm inside, plasma outside, walls below and above, periodic along x. Poiseuille
/// (body force on plasma) and shear (walls moving in opposite directions) are the same case
/// with different keys; see cases/poiseuille.toml and cases/shear.toml.
#include <string>
#include <vector>

#include <memory>

#include "coupling/membrane_force.hpp"
#include "membrane/membrane_params.hpp"
#include "scenario/channel.hpp"
#include "sim/simulation.hpp"

namespace rbcsph::scenario {

struct CellCase {
    ChannelCase channel;           ///< domain, fluid (plasma), sph, drive, walls, time, output
    // [cytoplasm]
    Real cytoplasmDensity = 1050;  ///< kg/m^3 (paper Table 1)
    Real cytoplasmViscosity = 1e-3;  ///< Pa s (paper section 3.1)
    // [membrane]
    std::string preset = "section-2.1";
    int particles = 88;
    Real radius = 2.8e-6;          ///< m, initial circle (paper section 2.1)
    Real areaFraction = 0.55;      ///< se / (pi R0^2)
    Real membraneDensity = 1098;   ///< kg/m^3 (paper Table 1)
    Real membraneViscosity = 1e-3; ///< Pa s
    std::string shape = "relax";   ///< "relax" (computed now) or a shape.csv path
    std::string orientation = "across";  ///< major axis "across" the channel (y) or "along" it (x)
    Real centreX = 0, centreY = 0; ///< m (defaults: middle of the channel)
    Real clearanceOverDx = 0.75;   ///< lattice sites closer than this to the membrane are left empty
    membrane::MembraneParams params{};
    // [repulsion] (Monaghan 1994) between fluid, membrane and walls
    Real repulsionStrength = 0;    ///< D (m^2/s^2); "auto" = c^2
    bool repulsionAuto = true;
    Real repulsionCutoffOverDx = 0.75;
    // [drive]
    std::vector<std::string> drivenPhases{"plasma"};
    // [output]
    Real cellInterval = 0;         ///< s between rows of cell.csv
};

/// Read and validate every key (no file is touched). Throws UserError.
CellCase parseCellCase(io::Config& cfg);

struct BuiltCell {
    BuiltChannel base;             ///< params and particles of the whole system
    std::size_t membraneCount = 0, cytoplasmCount = 0, plasmaCount = 0, wallCount = 0, removed = 0;
    Real filledArea = 0;           ///< cytoplasm particles x dx^2 (m^2)
    Real membraneArea = 0;         ///< enclosed area of the ring at t = 0 (m^2)
    Real membraneTimeStep = 0;     ///< stability limit of the membrane springs (s)
    /// The sound speed's membrane term (fluid.sound_speed = "auto"; docs/equations.md section 9):
    Real flowStress = 0;           ///< tau: the cell-free flow's wall shear stress (Pa)
    Real halfLength = 0;           ///< a: half the rest shape's largest chord (m)
    Real maxCurvature = 0;         ///< kappa: the rest shape's largest curvature (1/m)
    Real pressureJump = 0;         ///< dp = tau a kappa (Pa)
    Real soundSpeedFlow = 0;       ///< Morris 1997 from the flow alone (m/s)
    Real soundSpeedMembrane = 0;   ///< sqrt(dp / (rho0_min delta)) (m/s)
};

/// The largest curvature of a closed ring (1/m): turning angle over the mean of the two
/// spring lengths at each point.
Real maxRingCurvature(const std::vector<Vec2>& ring);

/// Rest shape (relaxed now or loaded), rotated and placed; lattice filled (paper Figure 4).
/// The membrane particles get ids 0..n-1 in ring order (particle 0 is the tagged one).
BuiltCell buildCell(const CellCase& c);

/// The simulation of a built cell: the given particles (the built ones, or a checkpoint's) with
/// the case's SPH parameters and the membrane force term. The simulation owns the term;
/// `membrane` points to it (energies, clamp count). Not initialised.
struct CellSimulation {
    std::unique_ptr<sim::Simulation> sim;
    coupling::MembraneForce* membrane = nullptr;
};
CellSimulation makeCellSimulation(const CellCase& c, const BuiltCell& bc, ParticleSet particles);

/// Run it with outputs (cell.csv, membrane.csv, frames, summary.json, figures).
int runCellCase(io::Config& cfg, const struct RunOptions& opt);

}  // namespace rbcsph::scenario
