#pragma once
/// \file The one SPH pair loop: continuity (paper eq. 8), pressure and Morris 1997 viscosity
/// (paper eq. 9), and the Monaghan 1994 repulsion between the phase pairs a case wires up.
///
///   drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij
///   dv_i/dt   = - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij
///               + sum_j m_j mu_ij (r_ij . grad_i W_ij) / (rho_i rho_j (r_ij^2 + 0.01 h^2)) (v_i - v_j)
///               + sum_j [repulsion wired for (phase_i, phase_j)]
/// mu_ij = 4 mu_i mu_j / (mu_i + mu_j), the interface viscosity (viscosity_morris1997.hpp; Morris'
/// mu_i + mu_j for equal viscosities). Wall particles j enter with their Adami 2012 pressure and density, their prescribed velocity
/// in the continuity equation and their extrapolated velocity (wvx, wvy) in the viscous term.
/// Only non-wall particles are updated. Over a StripList each pair is visited once (Newton's third
/// law: i's share summed in registers, j's added to memory) in an order fixed by the list, so
/// results do not depend on the thread count; over a CellList (the reference) each i sums its
/// own neighbours.
#include <array>
#include <atomic>
#include <memory>
#include <functional>
#include <vector>

#include "core/particles.hpp"
#include "neighbor/batch_layout.hpp"
#include "neighbor/cell_list.hpp"
#include "neighbor/strip_list.hpp"
#include "simd/target.hpp"
#include "sph/eos.hpp"
#include "sph/kernel.hpp"
#include "sph/repulsion_monaghan1994.hpp"

namespace rbcsph::sph::kernels {
struct FluidKernels;
}

namespace rbcsph::sph {

/// The constants of the pair terms. The materials' own constants (rho0, mu) are columns of the
/// particle table (ParticleSet::rho0, mu), so every particle can have its own.
struct FluidParams {
    Real h = 0;            ///< smoothing length (m); support 2h
    Eos eos{};
    Real etaFactor = 0.01; ///< eta^2 = etaFactor h^2 in the viscous denominator (Morris 1997)
    /// The pair loop's viscous term (issue 14): false when an implicit step takes it
    /// (sph/viscous_operator.hpp), so the loop leaves it out (its mu/rho and mu_i are zeroed).
    bool viscousTerm = true;
    /// repulsion[a][b]: how a particle of phase a is pushed away from particles of phase b
    /// (strength 0: no repulsion). Keep it symmetric for momentum conservation.
    std::array<std::array<RepulsionMonaghan1994, kPhaseCount>, kPhaseCount> repulsion{};
    /// Set the repulsion between phases a and b, both ways, as the same acceleration law.
    void setRepulsion(Phase a, Phase b, RepulsionMonaghan1994 r) {
        repulsion[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = r;
        repulsion[static_cast<std::size_t>(b)][static_cast<std::size_t>(a)] = r;
    }
    /// Set it between phases of different particle masses (kg/m) so that the pair force is
    /// equal and opposite (momentum conserved): a on side a is D 2 m_b/(m_a + m_b) (...), and
    /// the other way round; for equal masses this is setRepulsion.
    void setRepulsionConservingMomentum(Phase a, Phase b, RepulsionMonaghan1994 r, Real massA, Real massB) {
        RepulsionMonaghan1994 ra = r, rb = r;
        ra.strength = r.strength * 2 * massB / (massA + massB);
        rb.strength = r.strength * 2 * massA / (massA + massB);
        repulsion[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = ra;
        repulsion[static_cast<std::size_t>(b)][static_cast<std::size_t>(a)] = rb;
    }};

class FluidForces {
public:
    /// `target`: the SIMD target of the vector kernels (0: the process-wide choice,
    /// simd::chosenTarget()).
    explicit FluidForces(FluidParams params, simd::Target target = 0);

    const FluidParams& params() const noexcept { return params_; }
    const CubicSpline2D& kernel() const noexcept { return kernel_; }
    /// Run the vector kernels on target t (one of simd::availableTargets(); 0: the process-wide
    /// choice) from the next call on.
    void setTarget(simd::Target t);
    simd::Target target() const noexcept { return target_; }

    /// p from the EOS (with each particle's rho0) for every non-wall particle.
    void computePressure(ParticleSet& ps) const;
    /// Overwrite drho, ax, ay of every non-wall particle with the pair sums (walls: zero).
    /// Precondition: pressures are current, the cell list was built on the current positions
    /// with cutoff >= 2h.
    void computeRates(ParticleSet& ps, const neighbor::CellList& cells);
    /// The same sums over a StripList's half list (the Simulation's path), plus the body-force
    /// acceleration per phase (m/s^2) on non-wall particles: per-particle quantities once, then
    /// a branch-free vector loop over the list's batches (sph/fluid_kernels.cpp, on the target's
    /// lanes: square root and divisions by hardware estimates refined by Newton steps, i.e. to
    /// round-off), each pair once. Precondition: the list is valid for the current positions
    /// (no particle moved more than skin/2 since its build) with cutoff >= 2h.
    void computeRates(ParticleSet& ps, const neighbor::StripList& list,
                      const std::array<Vec2, kPhaseCount>& bodyForce = {});
    /// Run the plain scalar pair loop (the reference with the vector loop's lanes, any target)
    /// instead of the vector one (tests, benchmarks).
    void useScalarPairLoop(bool on) noexcept { scalarPairLoop_ = on; }

    // computeRates over a StripList in its pieces, for a caller that runs them inside a
    // parallel region of its own (Simulation::step: one region, fewer barriers) or serially.
    /// Serially, after each build of the list (or a change of the particles' count or the
    /// target): what depends only on the list, the phases and the target (each particle's
    /// variant, the batches in the target's layout, the work per block), arrays sized.
    /// Does nothing if all that is current.
    void prepareList(const ParticleSet& ps, const neighbor::StripList& list);
    /// Particles [begin, end): with withPressure, p from the EOS (non-walls) first; then the
    /// quantities the pair loop reads once per particle (1/rho, p/rho^2, mu/rho) and the rates
    /// reset to the body force (m/s^2, per phase; walls: zero). No threads of its own: the
    /// caller shares the chunks out (simd::forChunks). Precondition: prepareList.
    void prepareRange(ParticleSet& ps, const std::array<Vec2, kPhaseCount>& bodyForce, bool withPressure,
                      std::size_t begin, std::size_t end);
    /// Particle shifting's concentration-gradient sums made by the vector pair loop on the
    /// same pairs (kernels::PairInputs::sx; sph/shifting_sun2017.hpp's formula, whose scalar
    /// loop ShiftingSun2017::computeSums is the reference): addPairSums adds them to sx, sy
    /// (zeroed by the caller) until cleared with nulls. Not with the scalar pair loop.
    struct ShiftSums {
        Real *sx = nullptr, *sy = nullptr;
        Real invWdx = 0, R = 0;  ///< 1/W(dx) and the anti-clumping R of the pair weight
    };
    void setShiftSums(const ShiftSums& s) noexcept { shiftSums_ = s; }
    /// Whether addPairSums can make them (the vector pair loop).
    bool makesShiftSums() const noexcept { return !scalarPairLoop_; }
    /// Work for one thread of the team beside the pair sums (the Simulation's force terms):
    /// `run` on the team's first or last thread (whichever balances the threads better) before
    /// its blocks, `seconds` (its time, as the caller measured it) taken off that thread's
    /// share of the blocks. It must not touch what the pair sums read or write.
    struct SideTask {
        std::function<void()> run;
        double seconds = 0;
    };
    /// The pair sums over the list's half list added to drho, ax, ay (prepareRange done on
    /// every particle). Called by every thread of the enclosing parallel region (each takes a
    /// contiguous range of blocks; an odd block waits for the two even blocks beside it, not
    /// for a barrier; one barrier at the end), or serially. Precondition: prepareList; between
    /// two calls in one region, a barrier. `beforePair(begin, end)`, if given, runs first for
    /// each pair of blocks b, b + 1 (b even), particles [begin, end), on the thread that runs
    /// block b, before it: all that block b's and b + 1's particles meet in the first colour is
    /// there (the Simulation updates the walls of the pair in it: no barrier of their own).
    void addPairSums(ParticleSet& ps, const neighbor::StripList& list,
                     const std::function<void(std::size_t, std::size_t)>& beforePair = {},
                     const SideTask* side = nullptr);

private:

    FluidParams params_;
    CubicSpline2D kernel_;
    simd::Target target_ = 0;
    const kernels::FluidKernels* kernels_ = nullptr;
    std::vector<Real> pOverRho2_, invRho_;
    std::vector<Real> muIr_;  // the StripList path: mu/rho per particle
    // Per particle, per list build: which variant of the pair loop its candidates need
    // (kernels::kWrap | kRep | kWalls | kUniform).
    std::vector<std::uint8_t> pairFlags_;
    // The half list in the target's layout, where it is not the list's own (8 lanes, masked).
    neighbor::PackedBatches packed_;
    bool ownBatches_ = false;
    // Per block of the list: its time (s), the work the threads share out: from its batches
    // until measured, then the lesser of its last two measurements (every kTimedEvery calls);
    // the measurement of the current call and of the one before. None changes a sum, only
    // which thread computes it.
    static constexpr std::uint64_t kTimedEvery = 16;
    std::vector<double> blockCost_, timedCost_, lastTimed_;
    std::size_t batchesCosted_ = 0;
    int timingsSinceBuild_ = 0;
    std::uint64_t pairCalls_ = 0;
    // Per block: the last call of addPairSums (its epoch) whose first colour has done it.
    std::unique_ptr<std::atomic<std::uint64_t>[]> blockDone_;
    std::uint64_t pairEpoch_ = 0;
    void waitFor(std::size_t block, std::uint64_t epoch) const;
    std::uint64_t flagsGeneration_ = ~std::uint64_t{0};
    neighbor::BatchLayout cacheLayout_{};
    bool scalarPairLoop_ = false;
    ShiftSums shiftSums_{};
};

}  // namespace rbcsph::sph
