#pragma once
/// \file Energies and forces of the closed spring ring (paper eqs. 1-5).
///
/// The formulas are small pure functions (one spring, one angle, the area penalty); the loop
/// over the ring is written once, in addForces / computeEnergies (STYLE.md habit 1). The
/// analytic derivatives are derived in docs/membrane.md. Everything is per unit depth: energies
/// J/m, forces N/m, positions m.
#include <span>

#include "core/types.hpp"
#include "membrane/membrane_params.hpp"

namespace rbcsph::membrane {

/// Energies of a ring (J/m), paper eqs. 1-4.
struct Energies {
    Real stretch = 0;  ///< E_l, eq. 1
    Real bend = 0;     ///< E_b, eq. 2
    Real area = 0;     ///< E_s, eq. 3
    /// Number of angles whose 1 + cos(theta) fell below kMinOnePlusCos and was clamped (a
    /// folded-back ring; zero in every physical state, reported so that it is never silent).
    int clampedAngles = 0;

    /// E = E_l + E_b + E_s, eq. 4.
    Real total() const noexcept { return stretch + bend + area; }
};

/// Floor of 1 + cos(theta) in the bending term: tan^2(theta/2) = (1 - cos)/(1 + cos) diverges
/// for a hairpin (theta -> pi). Below this floor the angle is treated as if 1 + cos were equal
/// to it (finite, very large restoring force) and counted in Energies::clampedAngles.
/// 1e-8 corresponds to theta = pi - 1.4e-4 rad, far beyond any physical ring.
inline constexpr Real kMinOnePlusCos = 1e-8;

/// One spring a -> b, eq. 1: energy and the force on b (the force on a is its negative).
struct SpringTerm {
    Real energy;   ///< 1/2 Kl ((l - l0)/l0)^2 (J/m)
    Vec2 forceOnB; ///< -dE/db = -Kl (l - l0)/l0^2 (b - a)/l (N/m)
};

/// Stretching of the spring between a and b (m); l = |b - a| > 0 is a precondition.
inline SpringTerm stretchSpring(Vec2 a, Vec2 b, Real kl, Real l0) noexcept {
    const Vec2 e = b - a;
    const Real l = norm(e);
    const Real strain = (l - l0) / l0;
    return {Real(0.5) * kl * strain * strain, (-kl * strain / (l0 * l)) * e};
}

/// One bending angle at `mid` between springs (prev, mid) and (mid, next), eq. 2.
struct BendTerm {
    Real energy;   ///< 1/2 Kb tan^2(theta/2) (J/m)
    Vec2 forcePrev;  ///< -dE/d(prev) (N/m)
    Vec2 forceNext;  ///< -dE/d(next); the force on mid is -(forcePrev + forceNext)
    bool clamped;    ///< 1 + cos(theta) was below kMinOnePlusCos
};

/// Bending at `mid` (paper eq. 2). With a = mid - prev, b = next - mid, c = cos(theta) =
/// a.b/(|a||b|), t(c) = tan^2(theta/2) = (1 - c)/(1 + c), dt/dc = -2/(1 + c)^2 and
/// dc/da = b/(|a||b|) - c a/|a|^2, dc/db = a/(|a||b|) - c b/|b|^2. Since a depends on prev with a
/// minus sign: F_prev = +1/2 Kb t'(c) dc/da, F_next = -1/2 Kb t'(c) dc/db.
/// Preconditions: |a| > 0, |b| > 0.
inline BendTerm bendAngle(Vec2 prev, Vec2 mid, Vec2 next, Real kb) noexcept {
    const Vec2 a = mid - prev;
    const Vec2 b = next - mid;
    const Real la2 = norm2(a);
    const Real lb2 = norm2(b);
    const Real inv = 1 / std::sqrt(la2 * lb2);
    Real c = dot(a, b) * inv;
    bool clamped = false;
    if (1 + c < kMinOnePlusCos) {
        c = kMinOnePlusCos - 1;
        clamped = true;
    }
    const Real onePlus = 1 + c;
    const Real t = (1 - c) / onePlus;
    const Real dtdc = -2 / (onePlus * onePlus);
    const Vec2 dcda = inv * b - (c / la2) * a;
    const Vec2 dcdb = inv * a - (c / lb2) * b;
    const Real h = Real(0.5) * kb * dtdc;
    return {Real(0.5) * kb * t, h * dcda, -h * dcdb, clamped};
}

/// Signed enclosed area of a closed polygon (shoelace), positive counter-clockwise (m^2).
Real signedArea(std::span<const Vec2> ring) noexcept;
/// Sum of the spring lengths of the closed ring (m).
Real perimeter(std::span<const Vec2> ring) noexcept;

/// Area penalty, eq. 3: E_s = 1/2 Ks ((s - se)/se)^2 (J/m).
inline Real areaEnergy(Real s, Real ks, Real se) noexcept {
    const Real d = (s - se) / se;
    return Real(0.5) * ks * d * d;
}
/// dE_s/ds = Ks (s - se)/se^2 (J/m^3). With ds/dr_i = 1/2 (r_{i+1} - r_{i-1}) x z, i.e.
/// ((y_{i+1} - y_{i-1})/2, -(x_{i+1} - x_{i-1})/2), the force is F_i = -dE_s/ds ds/dr_i.
inline Real areaEnergyDerivative(Real s, Real ks, Real se) noexcept {
    return ks * (s - se) / (se * se);
}

/// Add F_i = -dE/dr_i (N/m) of E = E_l + E_b + E_s (eq. 5) to `forces` and return the energies.
/// `ring` holds the positions (m) in ring order, already unwrapped (no periodic images), spring
/// i joining particle i and i+1 (mod N). Allocation-free, O(N). Preconditions (CHECKed):
/// ring.size() >= 3 and forces.size() == ring.size(); no two consecutive particles coincide.
Energies addForces(std::span<const Vec2> ring, const MembraneParams& params,
                   std::span<Vec2> forces);

/// The energies alone (J/m), same conventions as addForces.
Energies computeEnergies(std::span<const Vec2> ring, const MembraneParams& params);

/// Which terms addTermForces selects (used by tests and diagnostics).
enum class Term { Stretch, Bend, Area };
/// Add the force of one energy term only and return that term's energy (J/m).
Real addTermForces(std::span<const Vec2> ring, const MembraneParams& params, Term term,
                   std::span<Vec2> forces);

/// max_i |F_i| (N/m).
Real maxForce(std::span<const Vec2> forces) noexcept;
/// sqrt(sum_i |F_i|^2 / N) (N/m).
Real rmsForce(std::span<const Vec2> forces) noexcept;

}  // namespace rbcsph::membrane
