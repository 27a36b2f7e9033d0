#pragma once
/// \file Parameters of the 2D spring-network membrane (paper section 2.1, eqs. 1-3) and the two
/// stiffness presets. All quantities are SI per unit depth (REFERENCES.md section 1,
/// docs/units.md): the constants Kl, Kb, Ks are energies per unit depth in J/m.
#include <numbers>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace rbcsph::membrane {

/// The paper's reference ring: N = 88 particles on a circle of radius 2.8 um (section 2.1).
inline constexpr int kPaperParticles = 88;
/// Radius of the initial circle (m), paper section 2.1.
inline constexpr Real kPaperRadius = 2.8e-6;
/// Target area as a fraction of the initial circle's area, se = 0.55 pi R0^2 (paper eq. 3).
inline constexpr Real kPaperAreaFraction = 0.55;

/// Reference spring length of a ring of n particles on a circle of radius r0 (m): the chord
/// 2 r0 sin(pi/n), so that the initial regular polygon carries no stretching energy.
Real chordLength(int n, Real r0);

/// Stiffness constants as published, valid for the paper's ring (N = 88, R0 = 2.8 um).
struct Stiffness {
    Real kl;  ///< stretching constant Kl (J/m), eq. 1
    Real kb;  ///< bending constant Kb (J/m), eq. 2
    Real ks;  ///< area penalty Ks (J/m), eq. 3

    /// Section 2.1 text: Kl = Kb = 3e-12, Ks = 3e-8 (the default preset).
    static constexpr Stiffness section21() noexcept { return {3e-12, 3e-12, 3e-8}; }
    /// Table 1: Kl = 5e-8, Kb = 5e-10, Ks = 5e-5 (about 17,000 / 170 / 1,700 times stiffer).
    static constexpr Stiffness table1() noexcept { return {5e-8, 5e-10, 5e-5}; }
};

/// Names of the presets as used in case files ("section-2.1", "table-1").
const std::vector<std::string>& presetNames();
/// Preset by name; throws UserError listing the valid names for an unknown one.
Stiffness presetByName(const std::string& name);

/// Everything the energy kernels need (paper eqs. 1-3).
struct MembraneParams {
    Real kl = 0;  ///< stretching constant Kl (J/m), eq. 1
    Real kb = 0;  ///< bending constant Kb (J/m), eq. 2
    Real ks = 0;  ///< area penalty Ks (J/m), eq. 3
    Real l0 = 0;  ///< spring rest length (m), eq. 1
    Real se = 0;  ///< target enclosed area (m^2), eq. 3

    /// Bending rigidity of the continuum limit, kappa = Kb l0 / 4 (J), see docs/membrane.md.
    Real bendingRigidity() const noexcept { return kb * l0 / 4; }
    /// 2D stretching modulus of the continuum limit, Kl / l0 (N/m), see docs/membrane.md.
    Real stretchModulus() const noexcept { return kl / l0; }

    /// Section 2.1 preset for a ring of n particles on radius r0 (rescaled, see makeParams).
    static MembraneParams section21(int n = kPaperParticles, Real r0 = kPaperRadius,
                                    Real areaFraction = kPaperAreaFraction);
    /// Table 1 preset for a ring of n particles on radius r0 (rescaled, see makeParams).
    static MembraneParams table1(int n = kPaperParticles, Real r0 = kPaperRadius,
                                 Real areaFraction = kPaperAreaFraction);
};

/// Parameters for a ring of n particles on a circle of radius r0 (m) with target area
/// areaFraction * pi r0^2, from stiffnesses given for the paper's ring. The constants are
/// rescaled so that the continuum moduli stay those of the paper's ring:
///   Kl(n) = Kl * l0 / l0ref   (stretch modulus Kl/l0 fixed),
///   Kb(n) = Kb * l0ref / l0   (bending rigidity Kb l0/4 fixed),
///   Ks unchanged (E_s depends only on the area),
/// with l0 = chordLength(n, r0) and l0ref = chordLength(88, 2.8 um). Preconditions (CHECKed):
/// n >= 3, r0 > 0, 0 < areaFraction <= 1.
MembraneParams makeParams(Stiffness reference, int n, Real r0, Real areaFraction);

}  // namespace rbcsph::membrane
