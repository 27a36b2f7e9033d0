#pragma once
/// \file Lennard-Jones-type repulsion (Monaghan 1994), the paper's guard against fluid crossing
/// walls and the membrane (paper section 3.1, ref. [9]).
///   a_ij = D ((r0/r)^12 - (r0/r)^4) (r_i - r_j) / r^2   for r < r0, 0 beyond,
/// an acceleration (m/s^2) with D in m^2/s^2 (REFERENCES.md section 2). Purely repulsive for
/// r < r0 and zero at r = r0 (continuous, with a kink: the bracket's slope there is -8/r0).
#include "core/types.hpp"

namespace rbcsph::sph {

struct RepulsionMonaghan1994 {
    Real strength = 0;  ///< D (m^2/s^2)
    Real r0 = 0;        ///< cut-off distance (m), usually the particle spacing

    /// Factor g such that a_i = g * (r_i - r_j); r2 = |r_i - r_j|^2 > 0.
    constexpr Real factor(Real r2) const noexcept {
        if (r2 >= r0 * r0) return 0.0;
        const Real s2 = r0 * r0 / r2;  // (r0/r)^2
        const Real s4 = s2 * s2;
        return strength * (s4 * s4 * s4 - s4) / r2;
    }
};

}  // namespace rbcsph::sph
