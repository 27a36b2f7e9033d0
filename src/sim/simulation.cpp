#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "boundary/wall_adami2012.hpp"
#include "core/error.hpp"
#include "integrate/kick_drift.hpp"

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
    : params_(prepared(params)), ps_(std::move(initial)), fluid_(params_.fluid) {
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
}

void Simulation::addForceTerm(std::unique_ptr<ForceTerm> term) { terms_.push_back(std::move(term)); }

void Simulation::initialise() {
    rebuildNeighbours();
    computeForces();
    checkGuards();
}

void Simulation::step() {
    const Real dt = params_.dt;
    // The drift measures how far the particles moved since the list's build as it moves them.
    const bool listFits = list_.builtX().size() == ps_.size();
    const bool implicitViscosity = params_.viscousStep == ViscousStep::Implicit;
    Real moved2 = 0;
    {
        ScopedTimer t(timers_, tIntegrate_);
        // Implicit viscosity: the first kick, which sets the drift's velocity, takes the last
        // solve's viscous acceleration with the explicit one (docs/equations.md 7.1), so that
        // the particles drift with v^n where the two balance; the solve takes it out again.
        if (implicitViscosity) {
            addLaggedViscousAcceleration();
            vStartX_ = ps_.vx;  // v^n, for the walls' extrapolation in the solve
            vStartY_ = ps_.vy;
        }
        moved2 = integrate::kickDrift(ps_, params_.box, 0.5 * dt, dt, listFits ? list_.builtX().data() : nullptr,
                                      listFits ? list_.builtY().data() : nullptr, params_.wallsMove);
    }
    time_ += dt;
    ++step_;
    {
        ScopedTimer t(timers_, tNeighbours_);
        if (rebuildRequested_ || list_.needsRebuild(moved2, ps_.size()) ||
            (params_.reorderInterval > 0 && step_ % params_.reorderInterval == 0)) {
            // The sort and the list need finite positions inside the box: a bad state stops
            // here with the guards' message, not inside the sort.
            checkGuards();
            rebuildNeighbours();
        }
    }
    computeForces();
    bool screened = false;
    {
        // The second kick screens the state it leaves in the same pass; only when something
        // fails the screen do the guards' exact checks run (and name the particle).
        ScopedTimer t(timers_, tIntegrate_);
        screened = integrate::kickAndScreen(ps_, 0.5 * dt, guardScreen());
    }
    {
        ScopedTimer t(timers_, tGuards_);
        if (!screened) checkGuards();
    }
    if (implicitViscosity) {
        ScopedTimer t(timers_, tViscosity_);
        solveViscosity();
    }
}

void Simulation::addLaggedViscousAcceleration() {
    const std::size_t n = ps_.size();
    Real* __restrict ax = ps_.ax.data();
    Real* __restrict ay = ps_.ay.data();
    const Real* __restrict avx = ps_.avx.data();
    const Real* __restrict avy = ps_.avy.data();
#pragma omp parallel for simd schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {  // walls' avx, avy stay 0
        ax[i] += avx[i];
        ay[i] += avy[i];
    }
}

void Simulation::solveViscosity() {
    const sph::FluidParams& fp = fluid_.params();
    lastViscous_ = viscous_.step(ps_, list_, fluid_.kernel(), fp.etaFactor * fp.h * fp.h, params_.dt,
                                 params_.viscousSolver, 0.5, vStartX_.data(), vStartY_.data());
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
    {
        const integrate::StateScreen sc = guardScreen();
        const Real* __restrict x = ps_.x.data();
        const Real* __restrict y = ps_.y.data();
        const Real* __restrict vx = ps_.vx.data();
        const Real* __restrict vy = ps_.vy.data();
        const Real* __restrict rho = ps_.rho.data();
        const Real* __restrict ax = ps_.ax.data();
        const Real* __restrict ay = ps_.ay.data();
        const Real* __restrict rho0 = ps_.rho0.data();
        // One reduction (a Real): 0 if every particle passes, > 0 or NaN otherwise.
        Real bad = 0;
#pragma omp parallel for simd schedule(static) reduction(+ : bad) firstprivate(sc) if (n >= kParallelMinParticles)
        for (std::size_t i = 0; i < n; ++i) {
            bad += sc.rejects(x[i], y[i], vx[i], vy[i], ax[i], ay[i], rho[i], rho0[i]);
        }
        if (bad == 0) return;
    }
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
    throw InstabilityError(os.str());
}

}  // namespace rbcsph::sim
