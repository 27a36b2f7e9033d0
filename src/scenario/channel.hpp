#pragma once
/// \file The fluid of a scene and its walls: the lattice with the [walls] plates of a channel
/// periodic along x (start-up Poiseuille and Couette, the solver's validation cases; Morris, Fox
/// & Zhu 1997), or with [[wall]] bodies of any shape (walls.hpp), periodic or in a closed box.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "analysis/profile.hpp"
#include "integrate/timestep.hpp"
#include "io/config.hpp"
#include "io/csv_writer.hpp"
#include "scenario/run_output.hpp"
#include "scenario/walls.hpp"
#include "sim/simulation.hpp"

namespace rbcsph::scenario {

/// The keys of a channel case (SI units); see cases/poiseuille_startup.toml.
struct ChannelCase {
    std::string source;          ///< the case file (or source name), for messages of later checks
    Real length = 0;             ///< domain.length: periodic extent along x (m)
    Real width = 0;              ///< domain.width: wall to wall along y (m)
    bool periodic = true;        ///< domain.periodic: periodic along x, or a closed box
    Real spacing = 0;            ///< fluid.spacing: lattice spacing dx (m)
    Real density = 1025;         ///< fluid.density: plasma reference density (kg/m^3)
    Real viscosity = 1e-3;       ///< fluid.viscosity (Pa s)
    std::optional<Real> soundSpeed;  ///< fluid.sound_speed (m/s) or auto (Morris 1997)
    std::string eos = "linear";  ///< fluid.eos
    Real backgroundPressure = 0; ///< fluid.background_pressure (Pa)
    Real hOverDx = 1.3;          ///< sph.h_over_dx: smoothing length / spacing
    /// sph.regularisation: "none" (the paper's plain scheme) or "shifting" (Sun et al. 2017
    /// particle shifting of the fluid; sph/shifting_sun2017.hpp); default "none" for a
    /// channel, "shifting" for a cell.
    std::string regularisation = "none";
    int shiftingInterval = 20;   ///< sph.shifting_interval: steps between shifts
    Real shiftingCoefficient = 4;  ///< sph.shifting_coefficient: A in D = A h U (Sun et al. 2017: 4)
    Real bodyForce = 0;          ///< drive.body_force (m/s^2 along +x)
    Real bottomVelocity = 0;     ///< walls.bottom_velocity (m/s; [walls] plates only)
    Real topVelocity = 0;        ///< walls.top_velocity (m/s; [walls] plates only)
    /// [[wall]] bodies (and walls.layout), if the case has any; then
    /// `vessel` is their geometry. Without them, the [walls] plates at y = 0 and y = width.
    std::optional<WallsSpec> bodies;
    std::shared_ptr<const geometry::Walls> vessel;
    Real wallRepulsion = 0;      ///< walls.repulsion: Monaghan 1994 strength D (m^2/s^2), 0 = off
    Real endTime = 0;            ///< time.end (s)
    std::optional<Real> dt;      ///< time.dt (s) or auto
    Real dtSafety = 1.0;         ///< time.safety: fraction of the smallest stability limit for auto
    bool checkStability = true;  ///< time.check_stability: a given dt above its limit stops the run (exit 3)
    Real outputInterval = 0;     ///< output.interval (s)
    bool writeFrames = true;     ///< output.frames: write VTU frames
    Real checkpointInterval = 0; ///< output.checkpoint_interval (s of simulated time; 0 = none)
    long long maxParticles = 20'000'000;  ///< limits.max_particles (refused beyond)
    long long maxMemoryBytes = 8LL << 30;  ///< limits.max_memory_bytes: estimated peak memory refused beyond (B)
    long long maxSteps = 1'000'000'000;    ///< limits.max_steps: time steps refused beyond
    long long maxFrames = 100'000;         ///< limits.max_frames: output frames refused beyond
};

/// Read and validate every key (no file is touched); keys read before this call (e.g. case.kind)
/// count as used, and any other key is refused (cfg.finish()) before the cross-key checks.
/// Throws UserError.
/// `readMoreKeys`, if given, reads the keys of a case built on a channel (e.g. the cell case)
/// after the channel's own keys and before unknown keys are rejected.
/// `defaultRegularisation`: the default of sph.regularisation for this kind of case.
ChannelCase parseChannelCase(io::Config& cfg,
                             const std::function<void(const ChannelCase&)>& readMoreKeys = {},
                             const std::string& defaultRegularisation = "none");

/// The names sph.regularisation takes.
const std::vector<std::string>& regularisationNames();

/// UserError if end / dt exceeds limits.max_steps (done in parseChannelCase for a given dt; call
/// it with the chosen dt when dt = "auto", before touching the file system).
void checkStepCount(const io::Config& cfg, const ChannelCase& c, Real dt);

struct BuiltChannel {
    sim::SimulationParams params;
    ParticleSet particles;
    int across = 0, along = 0, wallLayers = 0;
    Real gap = 0;  ///< the widest passage of the fluid: twice the largest distance to a wall (m)
    Real soundSpeed = 0;
    bool soundSpeedAuto = false;
    integrate::TimeStepLimits limits;
    std::string dtChoice;  ///< how dt was chosen, for the log
    Real nu = 0;
    Real velocityScale = 0;  ///< the flow's peak speed without a cell (m/s): Morris' V, shifting's U
};

/// Lattice of plasma particles in [0, length) x [0, width) at spacing dx (offset dx/2), wall
/// layers of the same lattice below 0 and above width covering the kernel support. With
/// [[wall]] bodies: the fluid and the walls' particles as geometry::layParticles lays them (the
/// walls only within reach of the fluid); the walls stay in place and carry their surface
/// velocity (SimulationParams::wallsMove = false).
BuiltChannel buildChannel(const ChannelCase& c);

/// Analytic start-up velocity for this case (superposition of Poiseuille and Couette).
Real channelAnalytic(const ChannelCase& c, Real y, Real t);
/// The same for the flat channel `f` (walls at f.y0 and f.y0 + f.width) with c's fluid and drive.
Real channelAnalytic(const ChannelCase& c, const FlatChannel& f, Real y, Real t);
/// The [walls] plates of a channel case as a FlatChannel.
FlatChannel plateChannel(const ChannelCase& c);

/// The outputs of a channel of fluid between plates (issue 2's validation): at every frame the
/// plasma's binned x-velocity against the analytic start-up profile (profiles.csv) and its
/// L2/Linf errors relative to the peak speed; at the end the final profile with the steady
/// one (profile.csv) and the errors in summary.json.
class ChannelProfiles final : public RunObserver {
public:
    /// The reference profile v(y, t) (m/s).
    using Reference = std::function<Real(Real y, Real t)>;
    /// `at`: where each bin is compared with the series (BinAt::Centre for lattice rows).
    ChannelProfiles(const ChannelCase& c, const FlatChannel& f, int bins, const std::filesystem::path& dir,
                    const io::Checkpoint* resume, analysis::BinAt at = analysis::BinAt::Centre);
    /// Against another reference and its peak speed (layers of fluids, issue 14: their steady
    /// profile at every t).
    ChannelProfiles(const ChannelCase& c, const FlatChannel& f, int bins, const std::filesystem::path& dir,
                    const io::Checkpoint* resume, analysis::BinAt at, Reference reference, Real peak);
    void frame(const sim::Simulation& s) override;
    void finish(const sim::Simulation& s) override;
    void save(io::Checkpoint& c) const override;
    void summarise(const sim::Simulation& s, io::Json& j) const override;
    std::string headline() const override;

private:
    const ChannelCase& c_;
    FlatChannel f_;
    Reference reference_;
    int bins_;
    analysis::BinAt at_;
    std::filesystem::path dir_;
    Real peak_;
    io::CsvWriter profiles_;
    std::vector<Real> times_, l2_, linf_;
    Real steadyL2_ = 0, steadyLinf_ = 0, sphPeak_ = 0;
};

}  // namespace rbcsph::scenario
