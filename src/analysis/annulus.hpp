#pragma once
/// \file Taylor-Couette flow between concentric circles (REFERENCES.md section 5): the steady
/// azimuthal velocity v = A r + B / r, its start-up from rest by finite differences (the
/// transient reference), and the SPH particles' azimuthal velocity binned by radius.
#include <vector>

#include "analysis/profile.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

namespace rbcsph::analysis {

/// Fluid between r1 < r2, the inner circle spinning at omega1, the outer at omega2 (rad/s,
/// counter-clockwise).
struct TaylorCouette {
    Real r1 = 0, r2 = 0, omega1 = 0, omega2 = 0;
    /// v(r1) = omega1 r1, v(r2) = omega2 r2:
    ///   A = (omega2 r2^2 - omega1 r1^2) / (r2^2 - r1^2),  B = (omega1 - omega2) r1^2 r2^2 / (r2^2 - r1^2).
    Real A() const noexcept { return (omega2 * r2 * r2 - omega1 * r1 * r1) / (r2 * r2 - r1 * r1); }
    Real B() const noexcept { return (omega1 - omega2) * r1 * r1 * r2 * r2 / (r2 * r2 - r1 * r1); }
    /// The steady azimuthal velocity (m/s).
    Real steady(Real r) const noexcept { return A() * r + B() / r; }
    /// The largest surface speed, max(|omega1| r1, |omega2| r2): the scale of the errors (the
    /// steady profile is monotonic between the walls, so this is its peak).
    Real peak() const noexcept;
};

/// The start-up from rest (both walls switched on at t = 0) of
///   dv/dt = nu (v'' + v'/r - v/r^2),  v(r1) = omega1 r1, v(r2) = omega2 r2,
/// by Crank-Nicolson on `cells` equal intervals (the first two steps backward Euler, which damp
/// the impulsive start), on the fixed time grid k * dt, dt = interval / ceil(interval /
/// (1e-3 (r2 - r1)^2 / nu)): the state at a time does not depend on the times asked before (a
/// resumed run's reference is the uninterrupted one's). Second order in space: with 400 cells
/// its steady state is A r + B / r to ~1e-6 of the peak.
class AnnulusStartup {
public:
    AnnulusStartup(const TaylorCouette& tc, Real nu, Real interval, int cells = 400);
    /// March to the grid time nearest t (>= the current time).
    void advanceTo(Real t);
    Real time() const noexcept { return t_; }
    /// v at radius r (linear between nodes), m/s.
    Real value(Real r) const;

private:
    void step(bool implicitEuler);
    TaylorCouette tc_;
    Real nu_, dr_, dt_, t_ = 0;
    long long steps_ = 0;
    std::vector<Real> v_;
};

/// The mean azimuthal velocity (r x v)/|r| about `centre` of the particles of `phase` in `bins`
/// equal radial bins between r1 and r2 (minimum image along x when the box is periodic). The
/// Profile's `y` holds the mean radius of the particles in each bin (the bin centre if empty:
/// the lattice's particles are not on circles) and `vx` the azimuthal velocity.
Profile binAzimuthalVelocity(const ParticleSet& ps, Phase phase, const Box& box, Vec2 centre, Real r1, Real r2,
                             int bins);

}  // namespace rbcsph::analysis
