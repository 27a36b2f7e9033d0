#pragma once
/// \file The Morris, Fox & Zhu (1997) viscous term between two particles, as small pure functions
/// shared by the explicit pair loop (fluid_forces.cpp), the implicit viscous operator
/// (viscous_operator.cpp) and the tests' references (docs/equations.md, sections 4.3 and 7.1):
///
///   (dv_i/dt)_visc = sum_j m_j mu_ij (r_ij . grad_i W_ij) / (rho_i rho_j (r_ij^2 + eta^2)) (v_i - v_j)
///                  = - sum_j m_j k_ij (v_i - v_j),
///   k_ij = -mu_ij F(r) r^2 / ((r^2 + eta^2) rho_i rho_j) >= 0     (F = (dW/dr)/r <= 0),
///
/// with the interface viscosity mu_ij = 4 mu_i mu_j / (mu_i + mu_j), twice the harmonic mean of
/// the two viscosities (Hu & Adams 2006; Cleary 1998's factor), in place of Morris' mu_i + mu_j,
/// twice the arithmetic mean. Both are 2 mu for equal viscosities; across a jump the harmonic mean
/// keeps the shear stress continuous (docs/equations.md 4.3 has the argument and the layered flows
/// that decided it). It is written as the arithmetic form times
///
///   s_ij = mu_ij / (mu_i + mu_j) = 4 mu_i mu_j / (mu_i + mu_j)^2 = 1 - ((mu_i - mu_j)/(mu_i + mu_j))^2,
///
/// which is exactly 1 for equal viscosities, so that a fluid of one viscosity gives bit for bit
/// what the arithmetic form gave.
#include "core/types.hpp"

namespace rbcsph::sph {

/// s_ij (dimensionless, in (0, 1]): the interface viscosity over Morris' mu_i + mu_j (1 when
/// both are 0: the term vanishes anyway).
constexpr Real interfaceViscosityFactor(Real mui, Real muj) noexcept {
    const Real sum = mui + muj;
    const Real d = (mui - muj) / (sum > 0 ? sum : 1.0);  // an unconditional division: vectorises
    return 1.0 - d * d;
}

/// The interface viscosity mu_ij = (mu_i + mu_j) s_ij (Pa s).
constexpr Real interfaceViscosity(Real mui, Real muj) noexcept {
    return (mui + muj) * interfaceViscosityFactor(mui, muj);
}

/// k_ij (m/(kg s), so that m_j k_ij is a rate, 1/s): the pair's viscous coefficient above, >= 0.
/// F: the kernel's gradFactor at r (1/m^4), r2 = r^2, eta2 = eta^2 (m^2), invRhoI/J = 1/rho.
constexpr Real morrisViscousCoefficient(Real F, Real r2, Real eta2, Real mui, Real muj, Real invRhoI,
                                        Real invRhoJ) noexcept {
    return -interfaceViscosity(mui, muj) * F * r2 / (r2 + eta2) * invRhoI * invRhoJ;
}

/// The same given 1/(r^2 + eta^2) (a loop that has it saves the division); `Uniform`: the caller
/// knows mu_i = mu_j, where the interface factor is exactly 1 (its division is skipped).
template <bool Uniform>
constexpr Real morrisViscousCoefficientInv(Real F, Real r2, Real invR2Eta2, Real mui, Real muj, Real invRhoI,
                                           Real invRhoJ) noexcept {
    const Real muij = Uniform ? mui + muj : interfaceViscosity(mui, muj);
    return -muij * F * r2 * invR2Eta2 * invRhoI * invRhoJ;
}

}  // namespace rbcsph::sph
