#pragma once
/// \file The implicit viscous step (docs/equations.md, section 7.1): the Morris 1997 viscous term
/// of fluid_forces.cpp (the same pair coefficient, viscosity_morris1997.hpp) integrated by
/// backward Euler over one step dt,
///
///   v_i^{n+1} + dt sum_j m_j k_ij (v_i^{n+1} - v~_j) = v*_i        for every non-wall particle i,
///
/// where v* is the velocity after the explicit kicks, v~_j = v_j^{n+1} for fluid j and the wall's
/// extrapolated velocity (Adami 2012; wvx, wvy, lagged: computed this step from the half-step
/// fluid velocities) for a wall j. Multiplied by m_i it is S v = b with S symmetric positive
/// definite (m_i m_j k_ij is symmetric in i, j):
///
///   (S v)_i = (m_i + sum_j w_ij) v_i - sum_{j fluid} w_ij v_j,   w_ij = dt m_i m_j k_ij,
///   b_i     = m_i v*_i + sum_{j wall} w_ij v~_j,
///
/// solved by Jacobi-preconditioned conjugate gradients (solver/cg.hpp) on the one vector
/// (v_x0, v_y0, v_x1, v_y1, ...) (both components of a particle side by side: one cache line).
/// Wall particles are identity rows with b = 0 (their velocity is prescribed; they are not
/// unknowns).
///
/// The pair weights w_ij depend only on positions, densities, masses and viscosities, which the
/// solve does not change: `assemble` computes them once per step over the StripList's half list
/// (each pair once, in the list's order: the candidates j > i of each particle, fluid pairs and
/// fluid-wall pairs apart, listed once per list build) and keeps the fluid pairs' weights in
/// that order; the product then reads them (the matrix's off-diagonal entries, kept in the
/// list's own layout; no general sparse matrix is built). Like FluidForces' pair loop, blocks of strips are
/// processed even ones at the same time, then odd ones, each in index order, so every sum
/// (the product's, and the solver's fixed-order reductions) has the same order for any thread
/// count.
#include <cstdint>
#include <span>
#include <vector>

#include "core/particles.hpp"
#include "neighbor/strip_list.hpp"
#include "solver/cg.hpp"
#include "solver/linear_operator.hpp"
#include "sph/kernel.hpp"

namespace rbcsph::sph {

/// The operator's loops (assemble, product) run on several threads only from this many
/// particles on, 8 times FluidForces' kParallelMinParticles: a solve has a few products per
/// step, each with three synchronisations (init, two colours), and on the shared 2-core
/// development machine (load ~6) the shear case (2,416 particles) spent 26.0 s in the solve on
/// two threads against 4.4 s on one (5,190 steps). The solver's own sums go parallel at the
/// same size (solver::kParallelMinEntries = 2 x this). Results do not depend on it: every sum
/// has the same order on any number of threads.
inline constexpr std::size_t kViscousParallelMinParticles = 8 * kParallelMinParticles;

/// How a fluid-wall pair w_fw (v_f - v~_w), v~_w = 2 v_w - <v>_w, enters the system (the wall
/// average <v>_w is lagged: taken from the velocities given to assemble):
///   Lagged:        w_fw on the diagonal, w_fw (2 v_w - <v>_w) in b;
///   SplitDiagonal: 2 w_fw on the diagonal, w_fw (2 v_w - <v>_w + v_f^lag) in b: the part that
///                  moves with v_f itself implicit, the difference <v>_w - v_f lagged.
/// Both have the same fixed points.
enum class WallCoupling { Lagged, SplitDiagonal };

class ViscousOperator final : public solver::LinearOperator {
public:
    /// The weights, diagonal and wall terms of S for the state in `ps` over `list` (valid for
    /// the current positions, cutoff >= 2h), eta2 = eta^2 (m^2), step dt (s). The walls'
    /// extrapolated velocities (Adami 2012) are taken from the fluid velocities lagVx, lagVy
    /// (null: ps.vx, ps.vy) with the same kernel sums as boundary/wall_adami2012.
    void assemble(const ParticleSet& ps, const neighbor::StripList& list, const CubicSpline2D& kernel, Real eta2,
                  Real dt, const Real* lagVx = nullptr, const Real* lagVy = nullptr);
    void setWallCoupling(WallCoupling c) noexcept { wallCoupling_ = c; }
    /// 2 n: (x, y) of particle 0, of particle 1, ...
    std::size_t size() const override { return 2 * n_; }
    void apply(std::span<const Real> x, std::span<Real> y) override;
    void diagonal(std::span<Real> d) const override;
    /// The walls' part of b: sum_{j wall} w_ij v~_j for each particle (x, y of particle i at 2i, 2i + 1).
    const std::vector<Real>& wallRhs() const noexcept { return wallRhs_; }
    /// Fluid pairs in reach at the last assemble (for the benchmarks and tests).
    std::size_t pairCount() const;
    /// Fluid-pair candidates of the half list (for the benchmarks).
    std::size_t candidateCount() const noexcept { return cand_.size(); }

private:
    std::size_t n_ = 0;
    const neighbor::StripList* list_ = nullptr;
    std::vector<Real> diag_;               ///< S_ii (walls: 1)
    std::vector<Real> wallRhs_;            ///< 2 n
    std::vector<std::uint8_t> wall_;       ///< 1 for wall rows
    WallCoupling wallCoupling_ = WallCoupling::SplitDiagonal;
    // Per list build (refreshCandidates): each row's half-list candidates j > i, fluid pairs
    // and fluid-wall pairs apart, in the list's order (candRow_: the row of each fluid candidate).
    void refreshCandidates(const ParticleSet& ps, const neighbor::StripList& list);
    std::uint64_t generation_ = ~std::uint64_t{0};
    std::vector<std::uint32_t> candStart_, cand_, candRow_, wallCandStart_, wallCand_;
    std::vector<Real> invLxOf_;
    // Per assemble: the weight of every candidate (0 for those out of reach; row i's are
    // [candStart_[i], candStart_[i + 1])), the product's matrix entries.
    std::vector<Real> candW_, wallW_;
    std::vector<Real> sumW_, sumVx_, sumVy_;  ///< walls: sum_f W_wf, then <v>_w
    std::vector<Real> invRho_;
    std::vector<std::size_t> blockWork_;   ///< per block: its fluid candidates + 1 (work shares)
};

/// The implicit viscous step of a Simulation: assemble, right-hand side and warm start from the
/// particles, solve, write back v and avx, avy.
class ImplicitViscosity {
public:
    /// v <- v^{n+1} for every non-wall particle, avx, avy <- (v^{n+1} - v*)/dt, where
    /// v* = v - lagged dt a_v on entry (a_v: avx, avy of the previous solve; `lagged` the
    /// fraction of it that the caller's kicks already applied, 1/2 in Simulation::step).
    /// Solved for the viscous increment d = v^{n+1} - v*: S d = b - S v*, stopped at a residual
    /// of `settings.tolerance` times that right-hand side, from d0 = dt a_v (the solution
    /// itself for a flow whose viscous acceleration does not change).
    /// lagVx, lagVy: the fluid velocities of the walls' extrapolation (null: v on entry).
    solver::CgStats step(ParticleSet& ps, const neighbor::StripList& list, const CubicSpline2D& kernel, Real eta2,
                         Real dt, const solver::CgSettings& settings, Real lagged = 0, const Real* lagVx = nullptr,
                         const Real* lagVy = nullptr);
    const ViscousOperator& op() const noexcept { return op_; }
    ViscousOperator& op() noexcept { return op_; }

private:
    ViscousOperator op_;
    solver::CgWorkspace work_;
    std::vector<Real> b_, x_, d_, sv_;
};

}  // namespace rbcsph::sph
