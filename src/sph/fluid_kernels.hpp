#pragma once
/// \file The vector kernels of sph::FluidForces, written once against Google Highway and compiled
/// for every SIMD target (sph/fluid_kernels.cpp); FluidForces picks a target's set with
/// `fluidKernels`. What they compute is the formula of sph/fluid_forces.hpp (the pair loop) and
/// sph/eos.hpp (the pressure); the plain reference loops stay in sph/fluid_forces.cpp.
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/particles.hpp"
#include "core/types.hpp"
#include "neighbor/batch_layout.hpp"
#include "neighbor/strip_list.hpp"
#include "simd/target.hpp"
#include "sph/eos.hpp"

namespace rbcsph::sph::kernels {

/// What the half-list pair loop reads and writes: per-particle arrays and constants.
struct PairInputs {
    const Real *x, *y, *vx, *vy, *wvx, *wvy, *m, *pr, *ir, *muIr;
    const Real* mu;  ///< the materials' viscosities, for the interface factor (issue 14)
    const std::int32_t* phase;
    Real *drho, *ax, *ay;
    Real rc2, eta2, invH;
    Real fInA, fInB;  ///< F = fInA + fInB q       for q < 1  (sigma/h^2 (-3 + 2.25 q))
    Real fOut;        ///< F = fOut (2 - q)^2 / r  for q >= 1 (-0.75 sigma/h)
    Real lx, invLx;   ///< box length and 1/lx for periodic images (0: a closed box)
    /// Particle shifting's concentration-gradient sums (sph/shifting_sun2017.hpp), on the steps
    /// that shift (the kShift variants): s_i += V_j g_ij r_ij, s_j -= V_i g_ij r_ij with
    /// V = m/rho (m times 1/rho here), g = [1 + R (W/W(dx))^4] F (shiftPairWeight), every pair
    /// of the half list but wall-wall ones; walls' own sums are not made.
    Real *sx = nullptr, *sy = nullptr;
    Real sigma = 0, shiftInvWdx = 0, shiftR = 0;  ///< the spline's sigma (for W), 1/W(dx), R
};

/// The repulsion a particle of one phase feels from (D) and exerts on (Dj) each phase, and the
/// squared cut-off of each pair (FluidParams::repulsion, one row per phase).
struct RepRow {
    std::array<Real, kPhaseCount> D{}, Dj{}, r0sq{};
};

/// Particles [i0, i1) of one phase and one variant, with their batches from `bt` on
/// (consecutive particles' batches are consecutive).
struct PairRun {
    std::size_t i0, i1;
    const neighbor::StripList::Batch* bt;
    const std::uint32_t* batchStart;  ///< particle i's batches: [batchStart[i], batchStart[i + 1])
    const RepRow* rep;
    Real mu;          ///< i's viscosity in the viscous term (0 when the loop has none)
    Real muMaterial;  ///< i's viscosity for the interface factor (issue 14; sph/viscosity_morris1997.hpp)
    bool wall;
};

/// The variants of the pair loop, by a particle's flags: periodic wrap (1), repulsion wired
/// for some pair (2), walls among its candidates or i a wall (4), every candidate of i's mass
/// and viscosity (8; only without 2 and 4); with particle shifting's sums (16: the steps
/// that shift).
inline constexpr std::uint8_t kWrap = 1, kRep = 2, kWalls = 4, kUniform = 8, kShift = 16;
inline constexpr std::size_t kVariants = 32;
using PairKernel = void (*)(const PairInputs&, const PairRun&);

/// The per-particle passes: the pressure of every non-wall particle from its EOS, and the
/// quantities the pair loop reads once per particle (1/rho, p/rho^2, mu/rho) with the rates
/// reset to the body force.
struct ParticleArrays {
    const Real *rho, *rho0, *mu;
    const std::int32_t* phase;
    Real* p;
    Real *ir, *pr, *muIr;  ///< 1/rho, p/rho^2, mu/rho
    Real *drho, *ax, *ay;
    /// 1, or 0 when the pair loop leaves the viscous term to an implicit step (issue 14):
    /// muIr = mu/rho times this.
    Real viscous = 1;
};
/// p = EOS(rho, rho0) for the non-wall particles of [begin, end).
using PressureKernel = void (*)(const ParticleArrays&, const Eos&, std::size_t begin, std::size_t end);
/// With WithPressure, the pressure first; then ir, pr, muIr of every particle of [begin, end),
/// drho = 0 and (ax, ay) = the body force of its phase (walls: gx, gy hold 0).
using PrepareKernel = void (*)(const ParticleArrays&, const Eos&, const std::array<Real, kPhaseCount>& gx,
                               const std::array<Real, kPhaseCount>& gy, bool withPressure, std::size_t begin,
                               std::size_t end);

/// One target's kernels and the layout its batches need.
struct FluidKernels {
    neighbor::BatchLayout layout;
    std::array<PairKernel, kVariants> pair;
    PressureKernel pressure;
    PrepareKernel prepare;
};
/// The kernels of target t (one of simd::compiledTargets()).
const FluidKernels& fluidKernels(simd::Target t);

}  // namespace rbcsph::sph::kernels
