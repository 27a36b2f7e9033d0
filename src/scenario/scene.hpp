#pragma once
/// \file A scene: what a case builds, from its parts. The fluid lattice and the walls
/// (buildChannel), the cells placed in it (placeCells), each particle's material, the
/// interactions wired between phases, the sound speed and the time step. One builder for every
/// case; one driver (runCase) runs any scene, with each part's outputs (RunObserver).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "integrate/timestep.hpp"
#include "scenario/case.hpp"
#include "scenario/cells.hpp"
#include "scenario/channel.hpp"
#include "scenario/run_output.hpp"
#include "sim/simulation.hpp"

namespace rbcsph::scenario {

struct Scene {
    CaseSpec spec;                ///< what it was built from
    sim::SimulationParams params;
    ParticleSet particles;        ///< the whole system, in id order
    std::vector<CellPart> cells;  ///< the cells, in the id order of their membranes
    /// The [[wall]] bodies' geometry (null for the [walls] plates of a channel): what a part
    /// placed in the scene asks "is this point fluid, how far is the nearest wall".
    std::shared_ptr<const geometry::Walls> walls;
    // The build's choices, for the log and summary.json.
    int across = 0, along = 0, wallLayers = 0;  ///< the lattice: sites across, along; wall layers per side
    Real gap = 0;                 ///< the fluid's widest passage (m): twice its largest distance to a wall
    Real soundSpeed = 0;
    bool soundSpeedAuto = false;
    CellSoundSpeed cellSound;   ///< with cells: the sound speed's flow and membrane terms
    integrate::TimeStepLimits limits;  ///< the fluid's limits (the membranes': CellPart)
    std::string dtChoice;         ///< how dt was chosen
    std::size_t removed = 0;      ///< lattice sites cleared around membranes
    Real fluidArea = 0;           ///< a [cells] population: the fluid's area before the cells (m^2)
    Real hematocrit = 0;          ///< and the hematocrit its cells reached (1)
    sph::RepulsionMonaghan1994 contact{};  ///< between membranes of different cells (two cells or more)
    std::array<std::size_t, kPhaseCount> counts{};  ///< particles of each phase as built

    /// The smallest stability limit of the step (s): the fluid's, and the membranes'.
    Real stableTimeStep() const noexcept;
    /// Which limit that is ("cfl", "viscous", "force", "membrane").
    std::string limiting() const;
    /// Particles of a phase as built (the particles may have been handed to a Simulation since).
    std::size_t count(Phase p) const noexcept { return counts[static_cast<std::size_t>(p)]; }
};

/// Build the scene of a validated case (no file touched). Throws UserError for what only the
/// build can tell (e.g. a cell that would touch a wall, a shape file with the wrong count).
Scene buildScene(const CaseSpec& spec);

/// The simulation of a scene: `particles` (the scene's, or a checkpoint's) with its parameters
/// and its force terms (the membrane forces of all the cells, one term with a ring per cell in
/// cell order; the contact between cells). Not initialised. `membranes`, if given, gets the
/// membrane term (owned by the simulation; null without cells).
std::unique_ptr<sim::Simulation> makeSimulation(const Scene& scene, ParticleSet particles,
                                                coupling::MembraneForces** membranes = nullptr);

/// The outputs of the scene's parts for a run in `dir`: the walls' (wall_outputs.hpp: walls.csv
/// and their guard; for fluid alone, the Taylor-Couette profiles between concentric circles and
/// the flux through the sections of a periodic vessel driven by a body force), the channel's
/// profiles (fluid alone between walls that form a flat channel), or each cell's metrics.
/// `membranes` as from makeSimulation (not null for a case with cells).
std::vector<std::unique_ptr<RunObserver>> makeObservers(const Scene& scene,
                                                        coupling::MembraneForces* membranes,
                                                        const std::filesystem::path& dir, const io::Checkpoint* resume);

/// The build's summary for the log (stderr): particle counts, sound speed, dt and its limits.
std::string describeScene(const Scene& scene);

}  // namespace rbcsph::scenario
