#pragma once
/// \file Simulation: owns the particles, the box, the neighbour structure and the force terms,
/// and advances them with kick-drift-kick. The whole time step is `step()` (one screen).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/box.hpp"
#include "core/force_term.hpp"
#include "core/particles.hpp"
#include "boundary/wall_adami2012.hpp"
#include "integrate/kick_drift.hpp"
#include "core/timers.hpp"
#include "neighbor/cell_list.hpp"
#include "neighbor/strip_list.hpp"
#include "simd/target.hpp"
#include "solver/cg.hpp"
#include "sph/fluid_forces.hpp"
#include "sph/shifting_sun2017.hpp"
#include "sph/viscous_operator.hpp"

namespace rbcsph::sim {

/// How the viscous term is integrated (issue 14; docs/equations.md section 7.1).
enum class ViscousStep {
    Explicit,  ///< in the pair loop, with the kicks (dt below 0.125 h^2/nu)
    Implicit   ///< backward Euler after the second kick, by conjugate gradients (sph/viscous_operator.hpp)
};

struct SimulationParams {
    Box box{};
    sph::FluidParams fluid{};
    /// Body-force acceleration per phase (m/s^2); a pressure gradient -dp/dx = rho0 * F.
    std::array<Vec2, kPhaseCount> bodyForce{};
    Real dt = 0;                ///< time step (s)
    /// Neighbour ranges (neighbor::StripList) are built with a skin of skinFraction x the
    /// kernel support and rebuilt, with the particles sorted again, when a particle has moved
    /// more than half the skin.
    Real skinFraction = 0.05;
    /// Also rebuild (and sort) at least every this many steps (0: only on displacement).
    int reorderInterval = 0;
    /// Guards (checked each step): density must stay within [1-band, 1+band] rho0.
    Real densityBand = 0.5;
    /// Wall particles move with their velocity (plates sliding along themselves, periodic in
    /// x), or stay in place and carry it as the surface velocity of a body that slides along
    /// itself (a spinning circle, walls of any shape).
    bool wallsMove = true;
    /// The SIMD target of the vector kernels (one of simd::availableTargets(); 0: the
    /// process-wide choice, simd::chosenTarget(): the best one, or RBCSPH_SIMD's).
    simd::Target simdTarget = 0;
    /// Particle shifting (Sun et al. 2017; sph/shifting_sun2017.hpp), every shifting.interval
    /// steps; none: the paper's plain scheme.
    std::optional<sph::ShiftingParams> shifting;
    /// The viscous term: explicit (the library's default) or implicit; the solver's tolerance
    /// and iteration limit for the implicit step.
    ViscousStep viscousStep = ViscousStep::Explicit;
    solver::CgSettings viscousSolver{};
};

/// The implicit viscous step's solves over a run (summary.json; kept in checkpoints).
struct ViscousSolveTotals {
    long long solves = 0;
    long long iterations = 0;
    int maxIterations = 0;
    Real maxResidual = 0;
};

class Simulation {
public:
    Simulation(SimulationParams params, ParticleSet initial);

    void addForceTerm(std::unique_ptr<ForceTerm> term);
    /// Run the vector kernels on SIMD target t from the next step on (one of
    /// simd::availableTargets(); 0: the process-wide choice). Tests compare targets with it.
    void setSimdTarget(simd::Target t);
    const std::vector<std::unique_ptr<ForceTerm>>& forceTerms() const noexcept { return terms_; }
    /// Compute pressures, wall states and accelerations of the initial state (a^0).
    void initialise();
    /// One kick-drift-kick step of dt. Throws InstabilityError when a guard trips.
    void step();

    Real time() const noexcept { return time_; }
    long long stepCount() const noexcept { return step_; }
    Real dt() const noexcept { return params_.dt; }
    const SimulationParams& params() const noexcept { return params_; }
    const ParticleSet& particles() const noexcept { return ps_; }
    ParticleSet& particles() noexcept { return ps_; }
    const std::vector<std::uint32_t>& indexOfId() const noexcept { return indexOfId_; }
    /// A cell list (cutoff = kernel support) on the current positions, built on first request
    /// after each step (for analysis; the step itself uses `neighbours()`). Not thread-safe.
    const neighbor::CellList& cells() const;
    const neighbor::StripList& neighbours() const noexcept { return list_; }
    /// Neighbour-list builds so far (the first one in initialise()).
    long long neighbourBuilds() const noexcept { return rebuilds_; }
    /// Shifts limited by their cap so far (sph::ShiftingParams::maxShift), and the sum of the
    /// volume constraint's density offsets (kg/m^3): for the summary, kept in checkpoints
    /// (setShiftingTotals).
    long long shiftsCapped() const noexcept { return shiftsCapped_; }
    Real volumeDensityOffsetTotal() const noexcept { return densityOffsetTotal_; }
    void setShiftingTotals(long long capped, Real densityOffset) noexcept {
        shiftsCapped_ = capped;
        densityOffsetTotal_ = densityOffset;
    }
    const Timers& timers() const noexcept { return timers_; }
    Timers& timers() noexcept { return timers_; }
    /// The neighbour ranges are state: the positions they were built from go into checkpoints,
    /// and restoreNeighbours() rebuilds the same ranges (particles are already in the order of
    /// that build), so a resumed run repeats the uninterrupted one bit for bit. Without a
    /// restore, a Simulation rebuilds (and sorts) at its first step or initialise().
    const std::vector<Real>& neighbourBuildX() const noexcept { return list_.builtX(); }
    const std::vector<Real>& neighbourBuildY() const noexcept { return list_.builtY(); }
    void restoreNeighbours(const std::vector<Real>& x0, const std::vector<Real>& y0);
    /// Restore time and step count (checkpoint restart).
    void setClock(Real time, long long step) { time_ = time; step_ = step; }
    /// The last implicit viscous solve (zeros before the first and with the explicit step).
    const solver::CgStats& lastViscousSolve() const noexcept { return lastViscous_; }
    /// Over the run so far; restored from a checkpoint with setViscousTotals.
    const ViscousSolveTotals& viscousTotals() const noexcept { return viscousTotals_; }
    void setViscousTotals(const ViscousSolveTotals& t) noexcept { viscousTotals_ = t; }

    /// Throw InstabilityError naming the check, step, time and particle id if the state is
    /// unphysical: NaN/Inf, a particle outside the box (along y, or along x after a jump
    /// longer than the box), density outside its band.
    void checkGuards() const;
    /// The bounds of the guards' quick screen (box, density band per phase).
    integrate::StateScreen guardScreen() const;

private:
    void computeForces();
    void rebuildNeighbours();
    /// The fluid's and the walls' caches of a new list (serial), after each build.
    void prepareCaches();
    /// The implicit viscous step, by every thread of the caller's team (core/team.hpp).
    solver::CgStats solveViscosityTeam();
    /// The last solve (lastViscous_) into the run's totals; throws InstabilityError when it did
    /// not converge.
    void accountViscousSolve();
    /// a += a_v of the last solve (avx, avy) and v^n kept (vStartX_, vStartY_) for particles
    /// [begin, end), before the first kick (vStartX_, vStartY_ sized first).
    void addLaggedViscousAcceleration(std::size_t begin, std::size_t end);
    /// The force terms' accelerations of a step (added_) sorted by chunk of kChunk particles
    /// into addedSorted_, [addedStart_[c], addedStart_[c + 1]) chunk c's, in the terms' order.
    void sortAddedByChunk(std::size_t chunks);
    /// Chunk c's added to ax, ay.
    void addTermsAccelerations(std::size_t chunk);

    SimulationParams params_;
    ParticleSet ps_;
    neighbor::StripList list_;
    mutable neighbor::CellList cells_;
    mutable long long cellsStep_ = -1;
    sph::FluidForces fluid_;
    boundary::WallsAdami2012 walls_;  ///< caches per list build, rebuilt from the list alone
    sph::ImplicitViscosity viscous_;  ///< scratch only: its warm start is the particles' avx, avy
    solver::CgStats lastViscous_{};
    std::vector<Real> vStartX_, vStartY_;  ///< v^n during a step (scratch: v at the step's start)
    ViscousSolveTotals viscousTotals_{};
    std::optional<sph::ShiftingSun2017> shifting_;  ///< scratch sums only: no state
    std::vector<std::unique_ptr<ForceTerm>> terms_;
    std::vector<std::uint32_t> indexOfId_;
    std::vector<AddedAcceleration> added_, addedSorted_;  ///< scratch of a step (sortAddedByChunk)
    std::vector<Real> teamParts_;  ///< each thread's part of the step's reductions (step)
    std::vector<std::size_t> addedStart_;
    double termsCost_ = 0;  ///< the force terms' time a step (s, smoothed): the pair sums' shares
    Timers timers_;
    std::size_t tNeighbours_, tPressure_, tWalls_, tFluid_, tTerms_, tIntegrate_, tViscosity_, tGuards_,
        tRegularisation_;
    long long shiftsCapped_ = 0;
    Real densityOffsetTotal_ = 0;
    Real time_ = 0;
    long long step_ = 0;
    long long rebuilds_ = 0;
    bool rebuildRequested_ = true;
    /// The pair loop's per-particle quantities (FluidForces) are those of the particles' current
    /// order, so the step may update them in the drift's pass.
    bool cachesCurrent_ = false;
};

}  // namespace rbcsph::sim
