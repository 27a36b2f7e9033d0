#pragma once
/// \file The cells of a scene (paper section 3): each a membrane ring at its rest shape with its
/// own cytoplasm inside, placed in the fluid lattice; and their outputs during a run (cell.csv,
/// membrane.csv, the cell's guards, its headline metrics). Poiseuille (body force on plasma) and
/// shear (walls moving in opposite directions) are the same scene with different keys; see
/// cases/poiseuille.toml and cases/shear.toml.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/cell_metrics.hpp"
#include "coupling/membrane_force.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/csv_writer.hpp"
#include "membrane/membrane_params.hpp"
#include "scenario/channel.hpp"
#include "scenario/run_output.hpp"
#include "sim/simulation.hpp"

namespace rbcsph::scenario {

/// One cell: its membrane model, rest shape, placement and cytoplasm (SI units).
struct CellSpec {
    // [cytoplasm]
    Real cytoplasmDensity = 1050;    ///< kg/m^3 (paper Table 1)
    Real cytoplasmViscosity = 1e-3;  ///< Pa s (paper section 3.1)
    // [membrane]
    std::string preset = "section-2.1";
    int particles = 88;
    Real radius = 2.8e-6;            ///< m, initial circle (paper section 2.1)
    Real areaFraction = 0.55;        ///< se / (pi R0^2)
    Real membraneDensity = 1098;     ///< kg/m^3 (paper Table 1)
    Real membraneViscosity = 1e-3;   ///< Pa s
    std::string shape = "relax";     ///< "relax" (computed now) or a shape.csv path
    std::string orientation = "across";  ///< major axis "across" the channel (y) or "along" it (x); "" when given by angle
    Real angle = 1.5707963267948966; ///< membrane.angle: the rest shape's major axis from +x (rad); from orientation by default
    Real centreX = 0, centreY = 0;   ///< m (defaults: middle of the channel)
    membrane::MembraneParams params{};
};

/// The cells of a case and what they share: the clearance around membranes, the fluid-membrane
/// repulsion, the driven phases and the sampling interval of cell.csv.
struct CellsSpec {
    std::vector<CellSpec> cells;
    Real clearanceOverDx = 0.75;     ///< lattice sites closer than this to a membrane are left empty
    Real repulsionStrength = 0;      ///< D (m^2/s^2) of Monaghan 1994; "auto" = c^2
    bool repulsionAuto = true;
    Real repulsionCutoffOverDx = 0.75;
    std::vector<std::string> drivenPhases{"plasma"};  ///< drive.phases
    Real cellInterval = 0;           ///< output.cell_interval: s between rows of cell.csv
};

/// Read the cells' keys ([membrane], [cytoplasm], drive.phases, output.cell_interval) after the
/// channel's own (`ch`) and before unknown keys are rejected. Throws UserError.
void readCellKeys(io::Config& cfg, const ChannelCase& ch, CellsSpec& c);
/// Cross-key checks of the cells (after cfg.finish()). Throws UserError.
void checkCellKeys(const io::Config& cfg, const ChannelCase& ch, CellsSpec& c);

/// One cell as built: its membrane is the particles with ids [firstId, firstId + membraneCount)
/// in ring order (particle firstId is the tagged one).
struct CellPart {
    std::int64_t firstId = 0;
    std::size_t membraneCount = 0, cytoplasmCount = 0;
    membrane::MembraneParams params{};
    Real filledArea = 0;         ///< cytoplasm particles x dx^2 (m^2)
    Real membraneArea = 0;       ///< enclosed area of the ring at t = 0 (m^2)
    Real membraneTimeStep = 0;   ///< stability limit of the membrane springs (s)
    Real halfLength = 0;         ///< a: half the rest shape's largest chord (m)
    Real maxCurvature = 0;       ///< kappa: the rest shape's largest curvature (1/m)
};

/// The sound speed of a scene with cells (fluid.sound_speed = "auto"; docs/equations.md
/// section 9): Morris 1997 from the flow, or more where the membranes' pressure jump needs it.
struct CellSoundSpeed {
    Real value = 0;            ///< the speed the scene runs with (m/s)
    bool automatic = false;    ///< fluid.sound_speed = "auto" (else given, kept)
    Real flow = 0;             ///< Morris 1997 from the flow alone (m/s)
    Real membrane = 0;         ///< sqrt(dp / (rho0_min delta)) (m/s)
    Real flowStress = 0;       ///< tau: the cell-free flow's wall shear stress (Pa)
    Real pressureJump = 0;     ///< dp = tau a kappa, the largest over the cells (Pa)
};

/// The largest curvature of a closed ring (1/m): turning angle over the mean of the two
/// spring lengths at each point.
Real maxRingCurvature(const std::vector<Vec2>& ring);

/// Rest shapes (relaxed now or loaded), rotated to membrane.angle and placed (UserError naming
/// the case file if a ring comes closer than one spacing to a wall: the [walls] plates, or the
/// [[wall]] bodies, in which case its centre may not lie inside one); the lattice sites of `fluid` inside
/// each ring become its cytoplasm, those within the clearance of a membrane are removed; the
/// membranes come first (ids 0.., cell by cell), then the remaining sites in their order (paper
/// Figure 4). Sets the cells' materials, the drive and the repulsion wiring (its "auto"
/// strength is the sound speed squared) on `params`, and each cell's membrane time-step limit.
/// `sound` comes in with the flow's speed (value, automatic) and leaves with the cells' terms;
/// an automatic speed is raised to cover the membranes' pressure jump (params.fluid.eos.c too).
/// Returns the cells; `removed` counts the cleared sites.
std::vector<CellPart> placeCells(const CellsSpec& c, const ChannelCase& ch, CellSoundSpeed& sound,
                                 ParticleSet& particles, sim::SimulationParams& params, std::size_t& removed);

/// The membrane force terms of the cells (one per cell), for a Simulation.
std::vector<std::unique_ptr<coupling::MembraneForce>> makeMembraneForces(const std::vector<CellPart>& cells);

/// The cell's outputs during a run: a row of cell.csv per sample (its metrics, energies and the
/// plasma speeds), its outline in membrane.csv per frame, its guards (fluid on the wrong side,
/// a self-crossing membrane: InstabilityError, exit 3), and its headline metrics in summary.json.
class CellObserver final : public RunObserver {
public:
    CellObserver(const CellsSpec& spec, const ChannelCase& ch, const CellPart& cell,
                 coupling::MembraneForce& force, const std::filesystem::path& dir, const io::Checkpoint* resume);
    void sample(const sim::Simulation& s) override;
    void frame(const sim::Simulation& s) override;
    void save(io::Checkpoint& c) const override;
    void summarise(const sim::Simulation& s, io::Json& j) const override;

private:
    const CellsSpec& spec_;
    const ChannelCase& channel_;
    const CellPart& cell_;
    coupling::MembraneForce& force_;  ///< its clamp count is restored on resume
    io::CsvWriter cellCsv_, outline_;
    /// In a vessel of [[wall]] bodies: cell_vessel.csv (the cell against x: its front and rear,
    /// the gap and axis there) and the throat (the narrowest section) it passes.
    std::optional<io::CsvWriter> vesselCsv_;
    std::vector<std::vector<Real>> vesselRows_;
    Real throatX_ = 0, throatGap_ = 0;
    analysis::CellTracker tracker_;
    /// Every row of cell.csv, kept for the summary (and in checkpoints, so that a resumed run's
    /// summary is the uninterrupted run's).
    std::vector<std::vector<Real>> rows_;
};

}  // namespace rbcsph::scenario
