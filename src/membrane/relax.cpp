#include "membrane/relax.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "core/error.hpp"
#include "membrane/ring_shape.hpp"

namespace rbcsph::membrane {

Real forceScale(const MembraneParams& params) noexcept {
    return params.kb / params.l0;
}

Real membraneFriction(Real viscosity, Real l0, Real r0, int mode) noexcept {
    const Real q = static_cast<Real>(mode) / r0;
    return 4 * viscosity * q * l0;
}

TimeScales timeScales(const MembraneParams& p, int n, Real r0, Real viscosity,
                      Real friction) noexcept {
    const Real lambdaMax = 4 * (p.kl + p.kb) / (p.l0 * p.l0) +
                           p.ks * static_cast<Real>(n) * p.l0 * p.l0 / (p.se * p.se);
    return {friction / lambdaMax, viscosity * r0 * r0 * r0 / p.bendingRigidity()};
}

namespace {

/// The objective handed to NLopt: E(r) + prox/2 sum |r - anchor|^2 in scaled variables
/// x = (r - origin)/L, f = (...)/Escale, with L = l0 and Escale = Kb, so that the force
/// criterion max |F_i| <= tol Kb/l0 (forceScale) reads max |grad_i f| <= tol.
struct Problem {
    const MembraneParams* params = nullptr;
    std::span<const Vec2> anchor;  ///< backward-Euler anchor r^n (empty for plain minimisation)
    Real prox = 0;                 ///< zeta/dt (N/m^2 per unit depth), 0 for plain minimisation
    Vec2 origin;
    Real length = 1;
    Real energyScale = 1;
    Real tolerance = 0;
    /// Also accept max |residual| <= relativeTolerance * max |F_i| (implicit steps: the energy of
    /// the early, compressed ring is 1e4 times the rest energy and its round-off hides residuals
    /// far below the step's own truncation error).
    Real relativeTolerance = 0;
    std::vector<Vec2> ring;
    std::vector<Vec2> forces;
    std::vector<double> bestX;
    double bestF = std::numeric_limits<double>::infinity();
    bool met = false;
    long long evaluations = 0;
    long long maxEvaluations = 0;
    std::vector<EnergySample>* history = nullptr;
};

double objective(unsigned nx, const double* x, double* grad, void* data) {
    auto& pr = *static_cast<Problem*>(data);
    const std::size_t n = nx / 2;
    for (std::size_t i = 0; i < n; ++i)
        pr.ring[i] = pr.origin + pr.length * Vec2{x[2 * i], x[2 * i + 1]};
    std::fill(pr.forces.begin(), pr.forces.end(), Vec2{});
    const Energies e = addForces(pr.ring, *pr.params, pr.forces);
    ++pr.evaluations;
    Real value = e.total();
    Real worst2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
        Vec2 residual = pr.forces[i];  // -d(objective)/dr_i
        if (pr.prox > 0) {
            const Vec2 d = pr.ring[i] - pr.anchor[i];
            value += Real(0.5) * pr.prox * norm2(d);
            residual -= pr.prox * d;
        }
        worst2 = std::max(worst2, norm2(residual));
        if (grad != nullptr) {
            const Real g = -pr.length / pr.energyScale;
            grad[2 * i] = g * residual.x;
            grad[2 * i + 1] = g * residual.y;
        }
    }
    const double f = value / pr.energyScale;
    if (f < pr.bestF) {
        pr.bestF = f;
        pr.bestX.assign(x, x + nx);
        if (pr.history != nullptr)
            pr.history->push_back({static_cast<Real>(pr.evaluations), e, maxForce(pr.forces)});
    }
    const Real worst = std::sqrt(worst2);
    const bool small = worst * pr.length / pr.energyScale <= pr.tolerance ||
                       worst <= pr.relativeTolerance * maxForce(pr.forces);
    if (small && f <= pr.bestF) {
        pr.met = true;
        throw nlopt::forced_stop();
    }
    if (pr.evaluations >= pr.maxEvaluations) throw nlopt::forced_stop();
    return f;
}

/// Run L-BFGS (with restarts) on pr from `ring`; returns the best positions found.
std::vector<Vec2> runLbfgs(Problem& pr, std::span<const Vec2> start, int maxRestarts,
                           int& restarts) {
    const std::size_t n = start.size();
    pr.ring.assign(start.begin(), start.end());
    pr.forces.assign(n, Vec2{});
    std::vector<double> x(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 s = (start[i] - pr.origin) / pr.length;
        x[2 * i] = s.x;
        x[2 * i + 1] = s.y;
    }
    pr.bestX = x;
    restarts = 0;
    // Stopping tolerances of NLopt itself are only a guard against spinning at round-off; the
    // real criterion is the force test inside the objective.
    constexpr double kRelativeFtol = 1e-15;
    constexpr unsigned kLbfgsMemory = 20;
    for (;;) {
        nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(2 * n));
        opt.set_min_objective(objective, &pr);
        opt.set_ftol_rel(kRelativeFtol);
        opt.set_vector_storage(kLbfgsMemory);
        double f = 0;
        pr.bestF = std::numeric_limits<double>::infinity();
        try {
            opt.optimize(x, f);
        } catch (const std::runtime_error&) {
            // forced_stop (criterion met or budget spent), roundoff_limited or a failure of the
            // line search: in every case continue from the best point seen.
        }
        x = pr.bestX;
        if (pr.met || pr.evaluations >= pr.maxEvaluations || restarts >= maxRestarts) break;
        ++restarts;
    }
    std::vector<Vec2> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = pr.origin + pr.length * Vec2{x[2 * i], x[2 * i + 1]};
    return out;
}

Vec2 meanPosition(std::span<const Vec2> ring) {
    Vec2 c;
    for (const Vec2& r : ring) c += r;
    return c / static_cast<Real>(ring.size());
}

void finishResult(RelaxResult& res, const MembraneParams& params, Real tolerance) {
    std::vector<Vec2> f(res.ring.size());
    res.energies = addForces(res.ring, params, f);
    res.maxForce = maxForce(f);
    res.rmsForce = rmsForce(f);
    res.converged = res.maxForce <= tolerance * forceScale(params);
}

}  // namespace

RelaxResult minimiseEnergy(std::vector<Vec2> start, const MembraneParams& params,
                           const MinimiseOptions& options) {
    RBCSPH_CHECK_GE(start.size(), std::size_t{3});
    Problem pr;
    pr.params = &params;
    pr.origin = meanPosition(start);
    pr.length = params.l0;
    pr.energyScale = params.kb;
    pr.tolerance = options.forceTolerance;
    pr.maxEvaluations = options.maxEvaluations;
    RelaxResult res;
    if (options.recordHistory) {
        std::vector<Vec2> f(start.size());
        const Energies e0 = addForces(start, params, f);
        res.history.push_back({0, e0, maxForce(f)});
        pr.history = &res.history;
    }
    res.ring = runLbfgs(pr, start, options.maxRestarts, res.restarts);
    res.evaluations = pr.evaluations;
    finishResult(res, params, options.forceTolerance);
    return res;
}

RelaxResult relaxDynamics(std::vector<Vec2> start, const MembraneParams& params,
                          const DynamicsOptions& o, Real finalForceTolerance) {
    RBCSPH_CHECK_GE(start.size(), std::size_t{3});
    RBCSPH_CHECK_GT(o.friction, 0.0);
    RBCSPH_CHECK_GT(o.timeEnd, 0.0);
    RBCSPH_CHECK_GT(o.firstStep, 0.0);
    RBCSPH_CHECK_GE(o.maxStep, o.firstStep);
    RBCSPH_CHECK_GE(o.stepGrowth, 1.0);
    RelaxResult res;
    std::vector<Vec2> f(start.size());
    {
        const Energies e0 = addForces(start, params, f);
        res.history.push_back({0, e0, maxForce(f)});
    }
    std::vector<Vec2> current = std::move(start);
    constexpr int kStepRestarts = 10;
    Real t = 0;
    Real dt = o.firstStep;
    while (t < o.timeEnd) {
        dt = std::min(dt, o.timeEnd - t);
        Problem pr;
        pr.params = &params;
        pr.anchor = current;
        pr.prox = o.friction / dt;
        pr.origin = meanPosition(current);
        pr.length = params.l0;
        pr.energyScale = params.kb;
        pr.tolerance = o.forceTolerance;
        pr.relativeTolerance = o.relativeTolerance;
        pr.maxEvaluations = std::numeric_limits<long long>::max();
        int restarts = 0;
        std::vector<Vec2> next = runLbfgs(pr, current, kStepRestarts, restarts);
        res.unconvergedSolves += pr.met ? 0 : 1;
        res.evaluations += pr.evaluations;
        ++res.restarts;
        current = std::move(next);
        t += dt;
        std::fill(f.begin(), f.end(), Vec2{});
        const Energies e = addForces(current, params, f);
        res.history.push_back({t, e, maxForce(f)});
        dt = std::min(dt * o.stepGrowth, o.maxStep);
    }
    res.ring = std::move(current);
    finishResult(res, params, finalForceTolerance);
    return res;
}

Real settlingTime(std::span<const EnergySample> history, Real fraction) noexcept {
    if (history.empty()) return 0;
    const Real end = history.back().energies.total();
    Real t = history.back().at;
    for (std::size_t k = history.size(); k-- > 0;) {
        if (std::abs(history[k].energies.total() - end) > fraction * std::abs(end)) break;
        t = history[k].at;
    }
    return t;
}

MinimumCheck checkMinimum(std::span<const Vec2> ring, const MembraneParams& params,
                          Real amplitude, std::uint64_t seed, const MinimiseOptions& options) {
    MinimumCheck c;
    c.energyBefore = computeEnergies(ring, params).total();
    std::vector<Vec2> start(ring.begin(), ring.end());
    perturbRandom(start, amplitude, seed);
    MinimiseOptions o = options;
    o.recordHistory = false;
    const RelaxResult r = minimiseEnergy(std::move(start), params, o);
    c.energyAfter = r.energies.total();
    c.relativeChange = (c.energyAfter - c.energyBefore) / c.energyBefore;
    for (std::size_t i = 0; i < ring.size(); ++i)
        c.maxDisplacement = std::max(c.maxDisplacement, norm(r.ring[i] - ring[i]));
    c.converged = r.converged;
    return c;
}

RelaxResult makeRestShape(const MembraneParams& params, int n, Real r0, Real mode2Amplitude,
                          const MinimiseOptions& options) {
    std::vector<Vec2> start = makeCircle(n, r0);
    constexpr int kSymmetryBreakingMode = 2;
    perturbMode(start, kSymmetryBreakingMode, mode2Amplitude);
    RelaxResult r = minimiseEnergy(std::move(start), params, options);
    if (!r.converged)
        throw InternalError("makeRestShape: the minimiser did not reach the force tolerance");
    r.ring = alignShape(r.ring, false, Vec2{});
    return r;
}

}  // namespace rbcsph::membrane
