#pragma once
/// \file The kernels of sph::ViscousOperator (the implicit viscous step, issue 14),
/// written once against Google Highway and compiled for every SIMD target
/// (sph/viscous_kernels.cpp, as sph/fluid_kernels.cpp); the operator picks a target's with
/// `viscousKernels`. It computes the pair terms of S over the StripList's half list, batch by
/// batch as the explicit pair loop does (contiguous loads of j's runs, no scatter): each lane
/// of each batch (a "slot": batch index times the target's lanes plus the lane) gets the pair's
/// weight. The operator's rows then read the slots (sph/viscous_operator.cpp).
#include <cstddef>
#include <cstdint>

#include "core/particles.hpp"
#include "core/types.hpp"
#include "neighbor/batch_layout.hpp"
#include "neighbor/strip_list.hpp"
#include "simd/target.hpp"
#include "sph/kernel.hpp"

namespace rbcsph::sph::viscous {

/// What the slot kernel reads and writes.
struct SlotInputs {
    const Real *x, *y, *m, *mu, *ir;  ///< positions, masses, viscosities, 1/rho
    const std::int32_t* phase;
    const neighbor::StripList::Batch* batches;  ///< the half list in the target's layout
    const std::uint32_t* batchStart;            ///< particle i's: [batchStart[i], batchStart[i + 1])
    Real rc2, eta2, dt, lx, invLx;              ///< invLx: 1/lx for minimum images (0: a closed box)
    CubicSpline2D kernel;
    /// Per slot (0 where the lane is unused or out of reach):
    Real* w;      ///< fluid-fluid and fluid-wall pairs: w_ij = dt m_i m_j k_ij (wall-wall: 0)
    Real* wallK;  ///< fluid-wall pairs: the kernel value W_ij (the walls' extrapolation; others 0)
};

/// Per particle: its pairs need minimum images (1); all its candidates have its mass and
/// viscosity (2).
inline constexpr std::uint8_t kSlotWrap = 1, kSlotUniform = 2;
/// The slots of particles [begin, end)'s batches, with each particle's flags.
using SlotKernel = void (*)(const SlotInputs&, const std::uint8_t* flags, std::size_t begin, std::size_t end);

/// S by rows: row i's entries [start[i], start[i + 1]), their partners and weights, and S_ii.
struct Rows {
    const std::uint32_t *start, *col;
    const Real *w, *diag;
};
/// y = S x over rows [begin, end) (interleaved vectors: x of particle i at 2i, y at 2i + 1):
/// y_i = S_ii x_i - sum_j w_ij x_j, the entries in row order (plain scalar code: on the
/// development machine the gather instructions were slower than plain loads; compiled per
/// target for its multiply-adds).
using ApplyKernel = void (*)(const Rows&, const Real* x, Real* y, std::size_t begin, std::size_t end);
/// y1 = S x1 and y2 = S x2 in one pass over the rows (each the same bits as ApplyKernel's).
using ApplyTwoKernel = void (*)(const Rows&, const Real* x1, Real* y1, const Real* x2, Real* y2, std::size_t begin,
                                std::size_t end);

/// One target's kernels and the layout of the batches the slot kernel reads.
struct ViscousKernels {
    neighbor::BatchLayout layout;
    SlotKernel slots;
    ApplyKernel apply;
    ApplyTwoKernel applyTwo;
};

/// The kernels of target t (one of simd::compiledTargets()).
const ViscousKernels& viscousKernels(simd::Target t);

}  // namespace rbcsph::sph::viscous
