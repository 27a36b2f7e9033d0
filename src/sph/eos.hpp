#pragma once
/// \file Equations of state for weakly compressible SPH, each phase with its own reference
/// density rho0 (REFERENCES.md section 1: a single rho0 gives spurious pressures).
///   linear (Morris 1997):  p = c^2 (rho - rho0) + p_b
///   tait (Monaghan 1994, Batchelor 1967):  p = B ((rho/rho0)^7 - 1) + p_b,  B = rho0 c^2 / 7
/// p_b is an optional uniform background pressure (Pa).
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"

namespace rbcsph::sph {

enum class EosKind { Linear, Tait };

/// Registry of EOS names (STYLE habit 5): "linear", "tait".
inline const std::vector<std::string>& eosNames() {
    static const std::vector<std::string> names{"linear", "tait"};
    return names;
}
inline EosKind eosFromName(std::string_view n) { return n == "tait" ? EosKind::Tait : EosKind::Linear; }

struct Eos {
    EosKind kind = EosKind::Linear;
    Real c = 1.0;           ///< artificial sound speed (m/s)
    Real background = 0.0;  ///< background pressure p_b (Pa)

    /// Pressure (Pa) from density (kg/m^3) and the phase's reference density rho0 (kg/m^3).
    /// Both laws are evaluated and one selected (no branch), so that loops over particles
    /// vectorise.
    Real pressure(Real rho, Real rho0) const noexcept {
        const Real linear = c * c * (rho - rho0) + background;
        const Real s = rho / rho0;
        const Real s2 = s * s, s3 = s2 * s;
        const Real tait = rho0 * c * c / 7.0 * (s3 * s3 * s - 1.0) + background;
        return kind == EosKind::Linear ? linear : tait;
    }
    /// Inverse: density (kg/m^3) from pressure (Pa), used for wall particles (Adami 2012).
    Real density(Real p, Real rho0) const noexcept {
        if (kind == EosKind::Linear) return rho0 + (p - background) / (c * c);
        // No clamp: a pressure below -B has no density; NaN then stops the run at the guard
        // (named, counted) instead of being hidden.
        const Real arg = 1.0 + 7.0 * (p - background) / (rho0 * c * c);
        return rho0 * std::pow(arg, 1.0 / 7.0);
    }
};

}  // namespace rbcsph::sph
