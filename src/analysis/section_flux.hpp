#pragma once
/// \file The volume flux of fluid through vertical cross-sections of a channel periodic along x
/// (per unit depth, m^2/s), and the lubrication-theory flux of a slowly varying channel driven by
/// a body force (REFERENCES.md section 5).
#include <functional>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace rbcsph::analysis {

/// The flux through the sections x = sections[k] (m^2/s per unit depth) and the area each sees
/// (m):
///   Q(x_k) = sum_i (m_i / rho0_i) vx_i w(x_i - x_k),   A(x_k) = sum_i (m_i / rho0_i) w(x_i - x_k)
/// over the non-wall particles, with w the 1D cubic B-spline of knot spacing `spacing` (support
/// 2 spacings each side, integral 1): the mass flux at the reference density, smoothed over +-2
/// spacings along x, so that a steady flow has the same Q through every section whatever its
/// small compression (the volume flux would vary as 1/rho). A(x_k) is the gap there as the
/// particles sample it: on rows of particles at that spacing w sums to one along each row and A
/// is the gap exactly; A / gap - 1 measures how far the particles are from such rows.
struct SectionFluxes {
    std::vector<Real> flux, area;
};
SectionFluxes sectionFlux(const ParticleSet& ps, const Box& box, const std::vector<Real>& sections, Real spacing);

/// Q = F L / (12 nu integral_0^L dx / h(x)^3) for body force F (m/s^2) and kinematic viscosity
/// nu, by the midpoint rule on `samples` points of [x0, x0 + L).
Real lubricationFlux(const std::function<Real(Real)>& gap, Real x0, Real L, Real F, Real nu, int samples);

}  // namespace rbcsph::analysis
