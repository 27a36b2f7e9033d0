#pragma once
/// \file The vector kernel of WallsAdami2012 (the four sums of a wall particle over its fluid
/// candidates), written once against Google Highway and compiled for every SIMD target
/// (boundary/wall_kernels.cpp). Its plain reference is wallSumsScalar in wall_adami2012.cpp.
#include <array>
#include <cstdint>

#include "core/particles.hpp"
#include "core/types.hpp"
#include "neighbor/batch_layout.hpp"
#include "neighbor/strip_list.hpp"
#include "simd/target.hpp"
#include "sph/kernel.hpp"

namespace rbcsph::boundary::kernels {

/// What the wall sums read.
struct WallInputs {
    const Real *x, *y, *vx, *vy, *p, *rho;
    const std::int32_t* phase;
    Real rc2, lx, invLx;          ///< squared cut-off; box length and 1/lx for periodic images
    sph::CubicSpline2D kernel;
    std::array<Real, kPhaseCount> gx, gy;  ///< body-force acceleration per phase (m/s^2)
};
/// The sums of wall w over its batches: sum W, sum v_f W (x, y), sum (p_f + rho_f g_f . r_wf) W.
struct WallSums {
    Real w = 0, vx = 0, vy = 0, p = 0;
};
/// The walls whose sums are wanted: wall k is particle walls[k], its batches are
/// batches[start[k], start[k + 1]), and its distances take the periodic image if wrap[k].
struct WallBatches {
    const std::uint32_t* walls;
    const std::uint32_t* start;
    const neighbor::StripList::Batch* batches;
    const std::uint8_t* wrap;
};
/// out[k] = the sums of wall k, for k in [begin, end).
using WallKernel = void (*)(const WallInputs&, const WallBatches&, std::size_t begin, std::size_t end, WallSums* out);

struct WallKernels {
    neighbor::BatchLayout layout;
    WallKernel sums;
};
/// The kernels of target t (one of simd::compiledTargets()).
const WallKernels& wallKernels(simd::Target t);

}  // namespace rbcsph::boundary::kernels
