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
/// solve does not change: `assemble` computes them once per step and keeps them, the product
/// then reads them (no general sparse matrix library). S is stored by rows: each row lists its
/// fluid partners and its wall partners (from the StripList's half list, once per list build:
/// every pair in both of its rows, in the list's order), so every row's sums are computed by one
/// thread from its own entries, in a fixed order, and no row writes another's: the results do
/// not depend on the thread count, and rows need no colouring. The weight of a pair is computed
/// once, over the half list's batches by the vector kernel of the SIMD target
/// (sph/viscous_kernels.cpp: contiguous loads, no scatter), and read by both its rows (S
/// exactly symmetric).
#include <cstdint>
#include <span>
#include <vector>

#include "core/particles.hpp"
#include "simd/target.hpp"
#include "neighbor/batch_layout.hpp"
#include "neighbor/strip_list.hpp"
#include "solver/cg.hpp"
#include "solver/linear_operator.hpp"
#include "sph/kernel.hpp"
#include "sph/viscous_kernels.hpp"

namespace rbcsph::sph {

/// Called from serial code (tests, benchmarks), the operator and the step open a parallel
/// region of their own only from this many particles on: each call is then a fork and join.
/// Inside Simulation::step they run in the step's region (core/team.hpp), on its threads from
/// kParallelMinParticles on, with barriers only. Results do not depend on either: every sum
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
    /// `target`: the SIMD target of the row kernels (0: the process-wide choice).
    explicit ViscousOperator(simd::Target target = 0) { setTarget(target); }
    /// Run the row kernels on target t (one of simd::availableTargets(); 0: the process-wide choice).
    void setTarget(simd::Target t);
    simd::Target target() const noexcept { return target_; }
    /// The weights, diagonal and wall terms of S for the state in `ps` over `list` (valid for
    /// the current positions, cutoff >= 2h), eta2 = eta^2 (m^2), step dt (s). The walls'
    /// extrapolated velocities (Adami 2012) are taken from the fluid velocities lagVx, lagVy
    /// (null: ps.vx, ps.vy) with the kernel sums of boundary/wall_adami2012.
    void assemble(const ParticleSet& ps, const neighbor::StripList& list, const CubicSpline2D& kernel, Real eta2,
                  Real dt, const Real* lagVx = nullptr, const Real* lagVy = nullptr);
    /// The same, by every thread of the caller's team (core/team.hpp; ImplicitViscosity's).
    void assembleTeam(const ParticleSet& ps, const neighbor::StripList& list, const CubicSpline2D& kernel, Real eta2,
                      Real dt, const Real* lagVx, const Real* lagVy);
    void setWallCoupling(WallCoupling c) noexcept { wallCoupling_ = c; }
    /// 2 n: (x, y) of particle 0, of particle 1, ...
    std::size_t size() const override { return 2 * n_; }
    void apply(std::span<const Real> x, std::span<Real> y) override;
    /// y1 = S x1 and y2 = S x2 in one pass (each the same bits as apply's).
    void applyTwo(std::span<const Real> x1, std::span<Real> y1, std::span<const Real> x2, std::span<Real> y2);
    void applyTwoTeam(std::span<const Real> x1, std::span<Real> y1, std::span<const Real> x2, std::span<Real> y2);
    /// apply, called by every thread of a team, shares the rows out (the solver's products).
    bool sharesWork() const override { return true; }
    void diagonal(std::span<Real> d) const override;
    /// The walls' part of b: sum_{j wall} w_ij v~_j for each particle (x, y of particle i at 2i, 2i + 1).
    const std::vector<Real>& wallRhs() const noexcept { return wallRhs_; }
    /// Fluid pairs in reach at the last assemble (for the benchmarks and tests).
    std::size_t pairCount() const;
    /// Fluid pairs of the half list (for the benchmarks).
    std::size_t candidateCount() const noexcept { return halfPairs_; }

private:
    std::size_t n_ = 0;
    simd::Target target_ = 0;
    const viscous::ViscousKernels* kernels_ = nullptr;
    std::vector<Real> diag_;               ///< S_ii (walls: 1)
    std::vector<Real> wallRhs_;            ///< 2 n
    WallCoupling wallCoupling_ = WallCoupling::SplitDiagonal;
    // Per list build (refreshRows): the half list in the target's layout (the list's own, or
    // packed_), and the rows: each row's fluid partners and wall partners with the slots of
    // their weights (both rows of every pair of the half list, wall-wall pairs left out), in
    // the list's order.
    void refreshRows(const ParticleSet& ps, const neighbor::StripList& list);
    std::uint64_t generation_ = ~std::uint64_t{0};
    std::size_t halfPairs_ = 0;
    bool ownBatches_ = false;
    neighbor::PackedBatches packed_;
    const neighbor::StripList::Batch* batches_ = nullptr;
    const std::uint32_t* batchStart_ = nullptr;
    std::vector<std::uint8_t> flags_;  ///< per particle: viscous::kSlotWrap | kSlotUniform
    std::vector<std::uint32_t> fluidStart_, fluidCol_, fluidSlot_, wallStart_, wallCol_, wallSlot_;
    // Per assemble: the slots' weights (sph/viscous_kernels.hpp), every fluid entry's weight in
    // row order (the product's matrix entries, 0 out of reach), the walls' <v>_w, 1/rho.
    std::vector<Real> slotW_, slotWallK_, w_, avgVx_, avgVy_, invRho_;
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
    /// The same, by every thread of the caller's team (core/team.hpp: Simulation::step's
    /// region); every thread gets the same statistics.
    solver::CgStats stepTeam(ParticleSet& ps, const neighbor::StripList& list, const CubicSpline2D& kernel, Real eta2,
                             Real dt, const solver::CgSettings& settings, Real lagged, const Real* lagVx,
                             const Real* lagVy);
    const ViscousOperator& op() const noexcept { return op_; }
    ViscousOperator& op() noexcept { return op_; }

private:
    ViscousOperator op_;
    solver::CgWorkspace work_;
    std::vector<Real> b_, x_, d_, sv_, sd_, r0_, mvPartials_;
};

}  // namespace rbcsph::sph
