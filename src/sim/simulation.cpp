#include "sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <sstream>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "boundary/wall_adami2012.hpp"
#include "core/error.hpp"
#include "core/team.hpp"
#include "integrate/kick_drift.hpp"
#include "simd/chunks.hpp"

namespace rbcsph::sim {

namespace {
/// The parameters as the simulation uses them: with the implicit viscous step the pair loop
/// leaves the viscous term out (issue 14).
SimulationParams prepared(SimulationParams p) {
    if (p.viscousStep == ViscousStep::Implicit) p.fluid.viscousTerm = false;
    return p;
}
}  // namespace

Simulation::Simulation(SimulationParams params, ParticleSet initial)
    : params_(prepared(params)), ps_(std::move(initial)), fluid_(params_.fluid, params_.simdTarget),
      walls_(fluid_.target()) {
    params_.simdTarget = fluid_.target();
    viscous_.op().setTarget(params_.simdTarget);
    RBCSPH_CHECK_GT(params_.dt, 0.0);
    RBCSPH_CHECK_EQ(ps_.rho0.size(), ps_.size());
    for (std::size_t i = 0; i < ps_.size(); ++i) RBCSPH_CHECK_GT(ps_.rho0[i], 0.0);
    indexOfId_.assign(ps_.size(), 0);
    for (std::size_t i = 0; i < ps_.size(); ++i) {
        RBCSPH_CHECK_LT(static_cast<std::size_t>(ps_.id[i]), ps_.size());
        indexOfId_[static_cast<std::size_t>(ps_.id[i])] = static_cast<std::uint32_t>(i);
    }
    tNeighbours_ = timers_.slot("neighbours");
    tPressure_ = timers_.slot("pressure");
    tWalls_ = timers_.slot("walls");
    tFluid_ = timers_.slot("fluid");
    tTerms_ = timers_.slot("membrane+coupling");
    tIntegrate_ = timers_.slot("integration");
    tViscosity_ = timers_.slot("viscosity");
    tGuards_ = timers_.slot("guards");
    tRegularisation_ = timers_.slot("regularisation");
    if (params_.shifting) shifting_.emplace(*params_.shifting, fluid_.kernel());
}

void Simulation::setSimdTarget(simd::Target t) {
    fluid_.setTarget(t);
    walls_.setTarget(fluid_.target());
    params_.simdTarget = fluid_.target();
    viscous_.op().setTarget(params_.simdTarget);
    if (list_.builtX().size() == ps_.size() && ps_.size() > 0) prepareCaches();  // the batches of the new layout
}

void Simulation::addForceTerm(std::unique_ptr<ForceTerm> term) { terms_.push_back(std::move(term)); }

void Simulation::initialise() {
    rebuildNeighbours();
    computeForces();
    cachesCurrent_ = true;
    checkGuards();
}

namespace {
/// The step's phase timers inside a parallel region: the main thread adds the time since its
/// last lap to a slot, right after each barrier (so a phase's time includes the wait for its
/// slowest thread).
class PhaseClock {
public:
    explicit PhaseClock(Timers& t) : t_(t), last_(std::chrono::steady_clock::now()) {}
    void lap(std::size_t slot) {
#if defined(_OPENMP)
        if (omp_get_thread_num() != 0) return;
#endif
        const auto now = std::chrono::steady_clock::now();
        t_.add(slot, std::chrono::duration<double>(now - last_).count());
        last_ = now;
    }

private:
    Timers& t_;
    std::chrono::steady_clock::time_point last_;
};
}  // namespace

void Simulation::step() {
    const Real dt = params_.dt;
    const std::size_t n = ps_.size(), chunks = simd::chunkCount(n);
    const simd::Target target = params_.simdTarget;
    // The drift measures how far the particles moved since the list's build as it moves them.
    const bool listFits = list_.builtX().size() == n;
    const integrate::KickDriftStep kick{&params_.box, 0.5 * dt, dt, listFits ? list_.builtX().data() : nullptr,
                                        listFits ? list_.builtY().data() : nullptr, params_.wallsMove};
    // The pressure and the pair loop's per-particle quantities follow the drift on the same
    // chunk while it is in cache, once the list's caches exist (they are redone after a
    // rebuild, which reorders the particles).
    const bool prepareNow = listFits && cachesCurrent_;
    // Implicit viscosity (issue 14): the first kick, which sets the drift's velocity, takes the
    // last solve's viscous acceleration with the explicit one (docs/equations.md 7.1), so that
    // the particles drift with v^n where the two balance; the solve takes it out again. v^n is
    // kept for the walls' extrapolation in the solve.
    const bool implicitViscosity = params_.viscousStep == ViscousStep::Implicit;
    if (implicitViscosity) {
        vStartX_.resize(n);
        vStartY_.resize(n);
    }
    const integrate::StateScreen screen = guardScreen();
    const long long nextStep = step_ + 1;
    const bool rebuildDue = rebuildRequested_ || (params_.reorderInterval > 0 && nextStep % params_.reorderInterval == 0);
    // The walls of each pair of blocks, updated in the pair loop's first colour by the thread
    // that runs the pair's first block (neighbours of those walls are final by then).
    const std::function<void(std::size_t, std::size_t)> walls = [this](std::size_t b, std::size_t e) {
        walls_.updateRange(ps_, list_, fluid_, params_.bodyForce, b, e);
    };
    // A throw inside the region (a guard before a rebuild, a force term) must not leave it:
    // kept, the rest of the step skipped by every thread, and rethrown after the region.
    std::exception_ptr failed;
    auto guarded = [&failed](auto&& f) {
        try {
            f();
        } catch (...) {
            failed = std::current_exception();
        }
    };
    // The force terms (the membranes, contact) on one thread beside the pair sums: they read
    // positions, not rates; their accelerations, sorted by chunk, are added in the second
    // kick's pass (the same additions in the same order as after the pair sums).
    sph::FluidForces::SideTask termsTask;
    double termsSeconds = 0;
    const Real timeAfter = time_ + dt;  // time_ at the step's end (the main thread sets it in the region)
    if (!terms_.empty()) {
        termsTask.seconds = termsCost_;
        termsTask.run = [&] {
            guarded([&] {
                const auto t0 = std::chrono::steady_clock::now();
                const ForceContext ctx{ps_, params_.box, indexOfId_, timeAfter};
                added_.clear();
                for (auto& term : terms_) term->accelerations(ctx, added_);
                sortAddedByChunk(chunks);
                termsSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            });
        };
    }
    PhaseClock clock(timers_);
    // Each thread's part of the two reductions (the largest displacement, the screen's count)
    // kPad apart, combined by every thread after a team barrier (core/team.hpp: no system
    // call): max and a count, the same in any order.
    constexpr std::size_t kPad = 8;
#if defined(_OPENMP)
    teamParts_.assign(2 * kPad * static_cast<std::size_t>(omp_get_max_threads()), 0.0);
#else
    teamParts_.assign(2 * kPad, 0.0);
#endif
    Real* const parts = teamParts_.data();
    auto partsMax = [parts](int threads, std::size_t k) {
        Real m = 0;
        for (int t = 0; t < threads; ++t) m = std::max(m, parts[2 * kPad * static_cast<std::size_t>(t) + k]);
        return m;
    };
    auto partsSum = [parts](int threads, std::size_t k) {
        Real s = 0;
        for (int t = 0; t < threads; ++t) s += parts[2 * kPad * static_cast<std::size_t>(t) + k];
        return s;
    };
    int teamSize = 1;
    Real bad = 0;
    // The implicit viscous solve and particle shifting run inside the region after the second
    // kick when its screen passed (the solve first, the shift only after a converged solve);
    // otherwise after the guards, each in a region of its own (the guards then stop the run).
    const bool shiftDue = shifting_ && shifting_->due(nextStep);
    // On a step that shifts, the vector pair loop makes the shift's sums on its own pairs
    // (zeroed in the first pass); the scalar pair loop leaves them to the shift's own loop.
    const bool shiftSumsInPairs = shiftDue && fluid_.makesShiftSums();
    if (shiftSumsInPairs) {
        shifting_->prepareSums(n);
        fluid_.setShiftSums({shifting_->sxData(), shifting_->syData(), shifting_->inverseWdx(),
                             shifting_->params().antiClumping});
    }
    const bool tailInRegion = implicitViscosity || shiftDue;
    bool shifted = false, solved = false;
    sph::ShiftResult shift;
    // The whole step in one parallel region, its phases separated by barriers (the main
    // thread's laps time them): kick + drift (+ EOS and per-particle quantities); the list
    // rebuild when due (one thread); the pair loop in two colours of blocks, the walls of each
    // pair of blocks updated in the first, the force terms beside it on one thread; the second
    // kick with its screen (and the terms' accelerations). Four synchronisations a step, the
    // region's start and end included: the fork and join ~2.8 us on the development guest with
    // two threads, the team's spin barriers ~0.3-0.5 us (core/team.hpp; one thread: no region,
    // no waits). The implicit viscous solve and the shift follow in the same region (their
    // loops shared out, core/team.hpp).
    teamRegion(n >= kParallelMinParticles, [&] {
        int tid = 0, threads = 1;
#if defined(_OPENMP)
        tid = omp_get_thread_num();
        threads = omp_get_num_threads();
#endif
        Real* const mine = parts + 2 * kPad * static_cast<std::size_t>(tid);
        Real movedMine = 0;
#pragma omp for schedule(static) nowait
        for (std::size_t c = 0; c < chunks; ++c) {
            const std::size_t b = c * simd::kChunk, e = std::min(n, b + simd::kChunk);
            if (implicitViscosity) addLaggedViscousAcceleration(b, e);
            movedMine = std::max(movedMine, integrate::kickDriftRange(ps_, kick, b, e, target));
            if (prepareNow) fluid_.prepareRange(ps_, params_.bodyForce, true, b, e);
            if (shiftSumsInPairs) shifting_->clearSums(b, e);
        }
        mine[0] = movedMine;
        teamBarrier();
        const Real moved2 = partsMax(threads, 0);
        clock.lap(tIntegrate_);
        // The rebuild decision, taken by every thread alike (no barrier: nothing changes the
        // list unless all have decided to rebuild, and then they wait for one another first).
        const bool rebuild = rebuildDue || list_.needsRebuild(moved2, n);
#pragma omp master
        {
            time_ += dt;
            step_ = nextStep;
            teamSize = threads;
        }
        if (rebuild) {
#pragma omp barrier
#pragma omp single
            // The sort and the list need finite positions inside the box: a bad state stops
            // here with the guards' message, not inside the sort. (The build's own loops run on
            // this thread alone here; rebuilds are hundreds of steps apart.)
            guarded([&] {
                checkGuards();
                rebuildNeighbours();
            });
            if (!failed) simd::forChunks(n, [&](std::size_t b, std::size_t e) { fluid_.prepareRange(ps_, params_.bodyForce, true, b, e); });
        }
        clock.lap(tNeighbours_);
        if (!failed && !prepareNow && !rebuild)  // the drift's pass had no caches to fill yet
            simd::forChunks(n, [&](std::size_t b, std::size_t e) { fluid_.prepareRange(ps_, params_.bodyForce, true, b, e); });
        clock.lap(tPressure_);
        if (!failed) {
            fluid_.addPairSums(ps_, list_, walls, terms_.empty() ? nullptr : &termsTask);
            clock.lap(tFluid_);
        }
        // The second kick screens the state it leaves in the same pass; only when something
        // fails the screen do the guards' exact checks run (and name the particle).
        if (!failed) {
            Real badMine = 0;
#pragma omp for schedule(static) nowait
            for (std::size_t c = 0; c < chunks; ++c) {
                if (!terms_.empty()) addTermsAccelerations(c);
                badMine += integrate::kickAndScreenRange(ps_, 0.5 * dt, screen, c * simd::kChunk,
                                                         std::min(n, (c + 1) * simd::kChunk), target);
            }
            mine[1] = badMine;
        }
        if (tailInRegion && !failed) {
            teamBarrier();
            // The screen's count is complete after the barrier.
            const Real badTeam = partsSum(threads, 1);
            clock.lap(tIntegrate_);
            bool converged = true;
            if (badTeam == 0 && implicitViscosity) {
                const solver::CgStats st = solveViscosityTeam();
                converged = st.converged;
#pragma omp master
                {
                    lastViscous_ = st;
                    solved = true;
                }
                clock.lap(tViscosity_);
            }
            if (badTeam == 0 && shiftDue && converged) {
                const Real tau = shifting_->params().interval * dt;
                const sph::ShiftResult r = shiftSumsInPairs ? shifting_->apply(ps_, params_.box, tau)
                                                            : shifting_->shift(ps_, list_, tau);
#pragma omp master
                {
                    shift = r;
                    shifted = true;
                }
                clock.lap(tRegularisation_);
            }
        }
    });
    clock.lap(tailInRegion ? tRegularisation_ : tIntegrate_);
    bad = partsSum(teamSize, 1);  // the region's end is a barrier
    if (shiftSumsInPairs) fluid_.setShiftSums({});
    if (!terms_.empty()) {
        // The terms' time is their own phase, taken out of the pair sums' that it ran beside.
        timers_.add(tTerms_, termsSeconds);
        timers_.add(tFluid_, -termsSeconds);
        termsCost_ = termsCost_ > 0 ? 0.5 * (termsCost_ + termsSeconds) : termsSeconds;
    }
    if (failed) std::rethrow_exception(failed);
    cachesCurrent_ = true;
    {
        ScopedTimer t(timers_, tGuards_);
        if (bad != 0) checkGuards();  // NaN != 0 too
    }
    if (implicitViscosity) {
        ScopedTimer t(timers_, tViscosity_);
        if (!solved) {
            teamRegion(n >= kParallelMinParticles, [&] {
                const solver::CgStats st = solveViscosityTeam();
#pragma omp master
                lastViscous_ = st;
            });
        }
        accountViscousSolve();
    }
    // Regularisation: the fluid particles shifted on the list the forces used (valid here); the
    // next drift measures the shift with its own displacement since the list's build.
    if (shiftDue && !shifted) {
        ScopedTimer t(timers_, tRegularisation_);
        teamRegion(n >= kParallelMinParticles, [&] {
            const sph::ShiftResult r = shifting_->shift(ps_, list_, shifting_->params().interval * dt);
#pragma omp master
            shift = r;
        });
        shifted = true;
    }
    if (shifted) {
        shiftsCapped_ += static_cast<long long>(shift.capped);
        densityOffsetTotal_ += shift.densityOffset;
    }
}

void Simulation::sortAddedByChunk(std::size_t chunks) {
    // A counting sort by chunk that keeps the terms' order inside each chunk; the counts go two
    // slots up, so that after the prefix sum and the fill addedStart_[c], addedStart_[c + 1]
    // bound chunk c's.
    addedStart_.assign(chunks + 2, 0);
    for (const AddedAcceleration& a : added_) ++addedStart_[a.index / simd::kChunk + 2];
    for (std::size_t c = 2; c < chunks + 2; ++c) addedStart_[c] += addedStart_[c - 1];
    addedSorted_.resize(added_.size());
    for (const AddedAcceleration& a : added_) addedSorted_[addedStart_[a.index / simd::kChunk + 1]++] = a;
}

void Simulation::addTermsAccelerations(std::size_t chunk) {
    for (std::size_t k = addedStart_[chunk]; k < addedStart_[chunk + 1]; ++k) {
        const AddedAcceleration& a = addedSorted_[k];
        ps_.ax[a.index] += a.ax;
        ps_.ay[a.index] += a.ay;
    }
}

void Simulation::addLaggedViscousAcceleration(std::size_t begin, std::size_t end) {
    Real* __restrict ax = ps_.ax.data();
    Real* __restrict ay = ps_.ay.data();
    Real* __restrict vx0 = vStartX_.data();
    Real* __restrict vy0 = vStartY_.data();
    const Real* __restrict vx = ps_.vx.data();
    const Real* __restrict vy = ps_.vy.data();
    const Real* __restrict avx = ps_.avx.data();
    const Real* __restrict avy = ps_.avy.data();
#pragma omp simd
    for (std::size_t i = begin; i < end; ++i) {  // walls' avx, avy stay 0
        ax[i] += avx[i];
        ay[i] += avy[i];
        vx0[i] = vx[i];
        vy0[i] = vy[i];
    }
}

solver::CgStats Simulation::solveViscosityTeam() {
    const sph::FluidParams& fp = fluid_.params();
    return viscous_.stepTeam(ps_, list_, fluid_.kernel(), fp.etaFactor * fp.h * fp.h, params_.dt,
                             params_.viscousSolver, 0.5, vStartX_.data(), vStartY_.data());
}

void Simulation::accountViscousSolve() {
    ++viscousTotals_.solves;
    viscousTotals_.iterations += lastViscous_.iterations;
    viscousTotals_.maxIterations = std::max(viscousTotals_.maxIterations, lastViscous_.iterations);
    viscousTotals_.maxResidual = std::max(viscousTotals_.maxResidual, lastViscous_.residual);
    if (lastViscous_.converged) return;
    std::ostringstream os;
    os.precision(4);
    os << "guard 'implicit viscous solve did not converge' at step " << step_ << ", t = " << time_
       << " s: relative residual " << lastViscous_.residual << " after " << lastViscous_.iterations
       << " conjugate-gradient iterations (tolerance " << params_.viscousSolver.tolerance << ", limit "
       << params_.viscousSolver.maxIterations
       << "); reduce time.dt, raise time.viscosity_max_iterations or check the case";
    throw InstabilityError(os.str());
}

integrate::StateScreen Simulation::guardScreen() const {
    const Box& b = params_.box;
    // Slightly inside the exact band, so that the screen never passes what the exact check
    // would refuse (the exact check has the last word).
    return integrate::StateScreen{b.xlo, b.xhi, b.ylo, b.yhi, (1.0 - params_.densityBand) * (1.0 + 1e-12),
                                  (1.0 + params_.densityBand) * (1.0 - 1e-12)};
}

void Simulation::restoreNeighbours(const std::vector<Real>& x0, const std::vector<Real>& y0) {
    RBCSPH_CHECK_EQ(x0.size(), ps_.size());
    RBCSPH_CHECK_EQ(y0.size(), ps_.size());
    const Real cutoff = fluid_.kernel().support();
    list_.build(params_.box, cutoff, params_.skinFraction * cutoff, x0, y0);
    rebuildRequested_ = false;
    cellsStep_ = -1;
    prepareCaches();
}

void Simulation::prepareCaches() {
    fluid_.prepareList(ps_, list_);
    walls_.prepareList(ps_, list_);
    // The per-particle quantities are not yet those of this list's order.
    cachesCurrent_ = false;
}

void Simulation::rebuildNeighbours() {
    const Real cutoff = fluid_.kernel().support();
    const Real skin = params_.skinFraction * cutoff;
    const std::vector<std::uint32_t> order = list_.sortOrder(params_.box, cutoff, skin, ps_.x, ps_.y);
    ps_.permute(order);
    if (vStartX_.size() == ps_.size()) {  // the step's copy of v^n follows its particles
        std::vector<Real> tx(ps_.size()), ty(ps_.size());
        for (std::size_t k = 0; k < order.size(); ++k) {
            tx[k] = vStartX_[order[k]];
            ty[k] = vStartY_[order[k]];
        }
        vStartX_.swap(tx);
        vStartY_.swap(ty);
    }
    for (std::size_t i = 0; i < ps_.size(); ++i)
        indexOfId_[static_cast<std::size_t>(ps_.id[i])] = static_cast<std::uint32_t>(i);
    list_.build(params_.box, cutoff, skin, ps_.x, ps_.y);
    ++rebuilds_;
    rebuildRequested_ = false;
    cellsStep_ = -1;
    prepareCaches();
}

const neighbor::CellList& Simulation::cells() const {
    if (cellsStep_ != step_) {
        cells_.build(params_.box, fluid_.kernel().support(), ps_.x, ps_.y);
        cellsStep_ = step_;
    }
    return cells_;
}

void Simulation::computeForces() {
    {
        ScopedTimer t(timers_, tPressure_);
        fluid_.computePressure(ps_);
    }
    {
        ScopedTimer t(timers_, tWalls_);
        walls_.update(ps_, list_, fluid_, params_.bodyForce);
    }
    {
        ScopedTimer t(timers_, tFluid_);
        fluid_.computeRates(ps_, list_, params_.bodyForce);
    }
    if (!terms_.empty()) {
        ScopedTimer t(timers_, tTerms_);
        const ForceContext ctx{ps_, params_.box, indexOfId_, time_};
        for (auto& term : terms_) term->addForces(ctx);
    }
}

void Simulation::checkGuards() const {
    const std::size_t n = ps_.size();
    const Box& b = params_.box;
    // The exact checks of one particle: 0 if it passes, else the first guard it trips.
    auto trips = [&](std::size_t i) {
        const bool finite = std::isfinite(ps_.x[i]) && std::isfinite(ps_.y[i]) && std::isfinite(ps_.vx[i]) &&
                            std::isfinite(ps_.vy[i]) && std::isfinite(ps_.rho[i]) && std::isfinite(ps_.ax[i]) &&
                            std::isfinite(ps_.ay[i]);
        const bool inside = ps_.y[i] >= b.ylo && ps_.y[i] <= b.yhi && ps_.x[i] >= b.xlo && ps_.x[i] < b.xhi;
        const Real rho0 = ps_.rho0[i];
        const bool band = std::fabs(ps_.rho[i] / rho0 - 1.0) <= params_.densityBand;
        return !finite ? 1 : !inside ? 2 : !band ? 3 : 0;
    };
    // Fast pass (vectorised, no branches): is anything wrong at all? The same screen as the
    // step's second kick applies, on the state as it is.
    if (integrate::passesScreen(ps_, guardScreen(), params_.simdTarget)) return;
    // First offending particle (smallest index) for a deterministic message.
    std::size_t i = 0;
    int kind = 0;
    while (i < n && (kind = trips(i)) == 0) ++i;
    if (kind == 0) return;
    std::ostringstream os;
    os.precision(6);
    const char* what = kind == 1 ? "non-finite value (NaN or Inf)"
                     : kind == 2 ? "particle left the domain (moved more than the box in a step, or out along y)"
                                 : "density outside its band";
    os << "guard '" << what << "' at step " << step_ << ", t = " << time_ << " s: particle id " << ps_.id[i]
       << " (" << phaseName(ps_.phaseOf(i)) << ") at (" << ps_.x[i] << ", " << ps_.y[i] << ") m, v = ("
       << ps_.vx[i] << ", " << ps_.vy[i] << ") m/s, rho = " << ps_.rho[i]
       << " kg/m^3; reduce time.dt or check the case";
    throw InstabilityError(os.str(), what, step_, ps_.id[i]);
}

}  // namespace rbcsph::sim
