#pragma once
/// \file No-slip walls of particle layers, Adami, Hu & Adams (2012), J. Comput. Phys. 231, 7057.
///
/// For each wall particle w, from the fluid particles f in its support (REFERENCES.md section 2):
///   p_w   = (sum_f p_f W_wf + sum_f rho_f (g_f - a_w) . r_wf W_wf) / sum_f W_wf   (r_wf = r_w - r_f)
///   rho_w = EOS^-1(p_w) with the wall particle's reference density (ParticleSet::rho0)
///   v~_w  = 2 v_w - sum_f v_f W_wf / sum_f W_wf      (used only in the viscous term)
/// g_f is the body-force acceleration acting on f; walls move at constant prescribed velocity
/// (a_w = 0). A wall particle with no fluid in reach keeps p = p_b, rho = rho0, v~ = v_w.
#include <array>
#include <cstdint>
#include <vector>

#include "boundary/wall_kernels.hpp"
#include "core/particles.hpp"
#include "neighbor/cell_list.hpp"
#include "neighbor/batch_layout.hpp"
#include "neighbor/strip_list.hpp"
#include "simd/target.hpp"
#include "sph/fluid_forces.hpp"

namespace rbcsph::boundary {

/// Update p, rho, wvx, wvy of every wall particle. Fluid pressures must be current.
void updateWallsAdami2012(ParticleSet& ps, const neighbor::CellList& cells, const sph::FluidForces& fluid,
                          const std::array<Vec2, kPhaseCount>& bodyForce);

/// The same over a StripList valid for the current positions (the Simulation's path). Once per
/// list build it finds the walls with fluid candidates and packs those candidates into batches
/// (runs of fluid indices, in the layout of the SIMD target); the other walls get the no-fluid
/// state. The sums are a vector kernel (boundary/wall_kernels.cpp) on the target's lanes.
class WallsAdami2012 {
public:
    /// `target`: the SIMD target of the vector kernel (0: the process-wide choice).
    explicit WallsAdami2012(simd::Target target = 0) { setTarget(target); }
    void update(ParticleSet& ps, const neighbor::StripList& list, const sph::FluidForces& fluid,
                const std::array<Vec2, kPhaseCount>& bodyForce);
    /// update in its pieces, for a caller that runs them inside a parallel region of its own
    /// (Simulation::step) or serially. Serially, after each build of the list (or a change of
    /// the particles or the target): the walls with fluid in reach and their batches; nothing
    /// if current.
    void prepareList(const ParticleSet& ps, const neighbor::StripList& list);
    /// The update as orphaned `omp for`s (called by every thread of the region; a barrier at
    /// its end), and each updated wall's per-particle quantities of the pair loop refreshed
    /// (fluid.prepareRange). Precondition: prepareList.
    void updateShared(ParticleSet& ps, const neighbor::StripList& list, sph::FluidForces& fluid,
                      const std::array<Vec2, kPhaseCount>& bodyForce);
    /// The same for the wall particles with index in [begin, end) alone, serially (the
    /// Simulation's step runs it per pair of blocks in the pair loop's first colour: the walls
    /// a block pair's particles meet). Precondition: prepareList.
    void updateRange(ParticleSet& ps, const neighbor::StripList& list, sph::FluidForces& fluid,
                     const std::array<Vec2, kPhaseCount>& bodyForce, std::size_t begin, std::size_t end);
    /// Run the plain scalar loop (the reference, any target) instead of the vector one (tests).
    void useScalarLoop(bool on) noexcept { scalar_ = on; }
    /// Run the vector kernel on target t (one of simd::availableTargets(); 0: the process-wide choice).
    void setTarget(simd::Target t);
    simd::Target target() const noexcept { return target_; }

private:
    void refresh(const ParticleSet& ps, const neighbor::StripList& list);
    /// The walls reached_[kb, ke).
    void updateReached(ParticleSet& ps, const neighbor::StripList& list, const sph::FluidForces& fluid,
                       const std::array<Vec2, kPhaseCount>& bodyForce, std::size_t kb, std::size_t ke);
    static constexpr std::size_t kWallChunk = 64;  ///< walls per call of the vector kernel

    simd::Target target_ = 0;
    neighbor::BatchLayout layout_{};
    std::uint64_t generation_ = ~std::uint64_t{0};
    std::size_t size_ = 0;
    std::vector<std::uint32_t> reached_, alone_;  ///< walls with / without fluid candidates
    std::vector<std::uint32_t> batchStart_;       ///< per reached wall (+ end)
    std::vector<std::uint8_t> wrap_;              ///< per reached wall: near the periodic edge
    std::vector<neighbor::StripList::Batch> batches_;
    neighbor::BatchLayout batchesLayout_{};       ///< the layout batches_ were packed in
    std::vector<kernels::WallSums> sums_;         ///< per reached wall, this update's
    bool scalar_ = false;
};

}  // namespace rbcsph::boundary
