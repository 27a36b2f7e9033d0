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
#include "coupling/membrane_contact.hpp"
#include "coupling/membrane_forces.hpp"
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
    /// membrane.stiffness_scale (every cell's default), cell[k].stiffness_scale, or a
    /// population's: multiplies Kl, Kb and Ks of the preset (1)
    Real stiffnessScale = 1;
    /// Where the cell was given, for messages: "membrane" (the one cell of [membrane]) or
    /// "cell[k]" (a [[cell]] table).
    std::string key = "membrane";
    std::string shapeKey = "membrane.shape";  ///< the key that named `shape`
    membrane::MembraneParams params{};      ///< the preset's constants times stiffnessScale
    membrane::MembraneParams restParams{};  ///< the preset's constants (the rest shape's relaxation)
};

/// A population of cells ([cells]): as many cells of the [membrane] model as enclose
/// `hematocrit` of the fluid's area (2D), placed at random without overlap and clear of the
/// walls (random sequential placement, reproducible for a seed), a fraction of them stiffer.
struct PopulationSpec {
    Real hematocrit = 0;      ///< cells.hematocrit: enclosed area / fluid area (1)
    std::uint64_t seed = 1;   ///< cells.seed
    Real stiffFraction = 0;   ///< cells.stiff_fraction: of the cells (rounded to a whole number)
    Real stiffScale = 10;     ///< cells.stiff_scale: their stiffness_scale (Hosseini & Feng 2009: ~10)
    int attempts = 20000;     ///< cells.attempts: random tries per cell before giving up
};

/// The cells of a case and what they share: the clearance around membranes, the fluid-membrane
/// repulsion, the driven phases and the sampling interval of cell.csv.
struct CellsSpec {
    std::vector<CellSpec> cells;     ///< given, or placed from `population` by buildScene
    std::optional<PopulationSpec> population;
    Real clearanceOverDx = 0.75;     ///< lattice sites closer than this to a membrane are left empty
    Real repulsionStrength = 0;      ///< D (m^2/s^2) of Monaghan 1994; "auto" = c^2
    bool repulsionAuto = true;
    Real repulsionCutoffOverDx = 0.75;
    /// Contact between cells (membrane particles of different cells, Monaghan 1994):
    /// membrane.contact_repulsion D (m^2/s^2; "auto" = c^2) within contact_cutoff_over_dx dx.
    Real contactStrength = 0;
    bool contactAuto = true;
    Real contactCutoffOverDx = 1.0;
    std::vector<std::string> drivenPhases{"plasma"};  ///< drive.phases
    Real cellInterval = 0;           ///< output.cell_interval: s between rows of cell.csv
};

/// Read the cells' keys ([membrane], [cytoplasm], [[cell]], drive.phases, output.cell_interval)
/// after the channel's own (`ch`) and before unknown keys are rejected. Without [[cell]] tables
/// the one cell is placed by membrane.centre_x, centre_y and orientation (or angle); each
/// [[cell]] table places one cell (centre, angle) and may change its preset, stiffness_scale,
/// shape, cytoplasm_density and cytoplasm_viscosity ([membrane] and [cytoplasm] give the
/// rest). Throws UserError.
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

/// The cells of a [cells] population (c.population set; c.cells holds the one [membrane]
/// model): enough cells for the hematocrit of the fluid's area (`fluidArea`, m^2), each placed
/// at a random centre and angle where its membrane stays a spacing clear of the walls and of
/// the cells before it (random sequential placement; the random numbers from a 64-bit
/// Mersenne twister seeded by cells.seed, turned into doubles by its top 53 bits, the same on
/// every platform); the first round(stiff_fraction n) of them get stiff_scale. UserError
/// (naming the hematocrit reached) if a cell finds no place in cells.attempts tries.
std::vector<CellSpec> populateCells(const CellsSpec& c, const ChannelCase& ch, const Box& box, Real fluidArea,
                                    Real& reached);

/// The membrane forces of all the cells (one term, a ring per cell in cell order), for a
/// Simulation; none without cells.
std::unique_ptr<coupling::MembraneForces> makeMembraneForces(const std::vector<CellPart>& cells);
/// The contact between the cells' membranes (none for fewer than two cells).
std::unique_ptr<coupling::MembraneContact> makeContact(const std::vector<CellPart>& cells,
                                                       const sph::RepulsionMonaghan1994& law);

/// The cells' outputs during a run: a row of cell.csv per cell per sample (its `cell` index,
/// metrics, energies and the plasma speeds), each outline in membrane.csv per frame, the guards
/// of each cell (fluid or another cell on the wrong side of its membrane, a self-crossing
/// membrane, two membranes crossing: InstabilityError naming the cells, exit 3), and
/// summary.json: the population's metrics at the top level (means over the cells; maxima for
/// `max_*`, sums for counts: a lone cell's own values) and each cell's under `cells`.
class CellObserver final : public RunObserver {
public:
    CellObserver(const CellsSpec& spec, const ChannelCase& ch, const std::vector<CellPart>& cells,
                 coupling::MembraneForces& forces, const std::filesystem::path& dir,
                 const io::Checkpoint* resume);
    void sample(const sim::Simulation& s) override;
    void frame(const sim::Simulation& s) override;
    void save(io::Checkpoint& c) const override;
    void summarise(const sim::Simulation& s, io::Json& j) const override;

private:
    /// One cell's summary keys (name, value, whether an integer).
    struct Item {
        std::string key;
        Real value;
        bool integer;
    };
    std::vector<Item> summaryOf(std::size_t k) const;

    const CellsSpec& spec_;
    const ChannelCase& channel_;
    const std::vector<CellPart>& cells_;
    coupling::MembraneForces& forces_;  ///< ring k is cell k; its clamp counts are restored on resume
    io::CsvWriter cellCsv_, outline_;
    /// In a vessel of [[wall]] bodies: cell_vessel.csv (each cell against x: its front and rear,
    /// the gap and axis there) and the throat (the narrowest section) they pass.
    std::optional<io::CsvWriter> vesselCsv_;
    std::vector<std::vector<std::vector<Real>>> vesselRows_;  ///< per cell
    Real throatX_ = 0, throatGap_ = 0;
    std::vector<analysis::CellTracker> trackers_;
    /// Every row of cell.csv, per cell, kept for the summary (and in checkpoints, so that a
    /// resumed run's summary is the uninterrupted run's).
    std::vector<std::vector<std::vector<Real>>> rows_;
};

}  // namespace rbcsph::scenario
