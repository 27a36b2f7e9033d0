#pragma once
/// \file Particle shifting (Sun, Colagrossi, Marrone & Zhang 2017, the delta+-SPH model,
/// Comput. Methods Appl. Mech. Engrg. 315, eq. 7; after Lind et al. 2012's Fickian shifting):
/// every `interval` steps, each particle of a shifted phase (plasma, cytoplasm) moves down the
/// gradient of the particle concentration,
///
///     dr_i = - D tau sum_j [1 + R (W_ij / W(dx))^4] V_j grad_i W_ij,     V_j = m_j / rho_j,
///
/// D = A h U (m^2/s; Sun's CFL Ma (2h)^2 per step of dt = A h U dt with A = 4, U the flow's
/// velocity scale), tau = interval x dt the time since the last shift, R = 0.2. The sum runs over
/// every particle within the support, walls and membrane included (a wall or the membrane
/// is where the fluid ends, not a void), so a uniform lattice, in the bulk, against a flat
/// wall row or around the ring, is not moved. The R term (Monaghan 2000's anti-clumping
/// weight) pushes close pairs apart harder than the plain gradient, which vanishes as r -> 0.
/// Each |dr_i| is capped at `maxShift` (m) and counted when it is. Membrane particles are not
/// shifted (they move with the fluid and their springs) and walls are not; both take part in
/// the sums. Velocities are left as they are: the shift is a small diffusion of positions
/// (D ~ 1e-9 m^2/s against nu ~ 1e-6 m^2/s for the cases here).
///
/// The volume constraint (`conserveVolume`): the total volume of a closed box's fluid,
/// sum_i m_i/rho_i over the non-wall particles, is constant in the continuum; the continuity
/// density of a shifted fluid drifts from it slowly and uniformly (docs/equations.md section 15).
/// After each shift every non-wall density gets the same offset
///     d rho = (sum m/rho - sum m/rho0) / sum m/rho^2
/// (one Newton step on sum m/(rho + d rho) = sum m/rho0, the total volume at the reference
/// densities): a uniform pressure offset c^2 d rho, the gauge of the pressure in a closed,
/// incompressible system. Not for open boundaries.
///
/// The pair term is a pure function (`shiftPairWeight`); the loop visits each pair of a
/// StripList's half list once (j's share with V_i and the opposite sign), blocks of strips in
/// two colours as the fluid loop, so that the sums do not depend on the thread count.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/strip_list.hpp"
#include "sph/kernel.hpp"

namespace rbcsph::sph {

struct ShiftingParams {
    Real diffusivity = 0;  ///< D = A h U (m^2/s)
    int interval = 1;      ///< steps between shifts (tau = interval dt)
    Real antiClumping = 0.2;  ///< R of the [1 + R (W/W(dx))^4] weight (Sun et al. 2017)
    Real spacing = 0;      ///< dx (m): W(dx) in the weight
    Real maxShift = 0;     ///< cap on |dr| per shift (m)
    /// Which phases are moved (plasma and cytoplasm by default).
    std::array<bool, kPhaseCount> shifted{true, true, false, false};
    /// Restore sum m/rho of the non-wall particles to sum m/rho0 after each shift.
    bool conserveVolume = true;
};

/// What one shift did: shifts limited by the cap, and the uniform density offset of the volume
/// constraint (kg/m^3; 0 without it).
struct ShiftResult {
    std::size_t capped = 0;
    Real densityOffset = 0;
};

/// The uniform density offset (kg/m^3) that brings sum m/rho over the non-wall particles back
/// to sum m/rho0 (one Newton step; exact to second order in the drift). Sums in a fixed order
/// (chunks of 256 particles in index order, the chunks' sums in chunk order), the same as
/// ShiftingSun2017::apply's on any number of threads.
Real volumeDensityOffset(const ParticleSet& ps);

/// Sun et al. 2017's default A in D = A h U: CFL Ma (2h)^2 = 4 h U dt for one step of dt.
inline constexpr Real kShiftingA = 4.0;

/// The pair weight g such that particle i's concentration-gradient sum gains V_j g r_ij and
/// j's loses V_i g r_ij: g = [1 + R (W/W(dx))^4] F, with W = W(r), F = (dW/dr)/r (so that
/// grad_i W_ij = F r_ij), invWdx = 1/W(dx). Pure: the Highway kernel can take it as it is.
constexpr Real shiftPairWeight(Real W, Real F, Real invWdx, Real R) noexcept {
    const Real w = W * invWdx;
    const Real w2 = w * w;
    return (1.0 + R * w2 * w2) * F;
}

/// The shift of one particle from its sum s = sum_j [..] V_j grad_i W_ij (1/m): -D tau s,
/// capped at maxShift (m). Returns true if the cap applied.
inline bool shiftFromSum(Real sx, Real sy, Real diffusivityTimesTau, Real maxShift, Real& dx, Real& dy) noexcept {
    dx = -diffusivityTimesTau * sx;
    dy = -diffusivityTimesTau * sy;
    const Real d2 = dx * dx + dy * dy;
    if (!(d2 > maxShift * maxShift)) return false;
    const Real f = maxShift / std::sqrt(d2);
    dx *= f;
    dy *= f;
    return true;
}

class ShiftingSun2017 {
public:
    ShiftingSun2017(ShiftingParams params, CubicSpline2D kernel);

    const ShiftingParams& params() const noexcept { return params_; }
    /// Is step number `step` (1, 2, ...) one that shifts?
    bool due(long long step) const noexcept { return params_.interval > 0 && step % params_.interval == 0; }
    /// The concentration-gradient sums of every particle (sx, sy; walls' own are not needed and
    /// left 0) over the list's half list. Precondition: the list is valid for the current
    /// positions (cutoff >= 2h).
    ///
    /// computeSums, apply and shift are called either by one thread outside any parallel region
    /// or by every thread of one (Simulation::step's): their loops are orphaned `omp for`s,
    /// shared out between the region's threads; the results are the same bits either way.
    void computeSums(const ParticleSet& ps, const neighbor::StripList& list);
    /// Move the shifted phases by -D tau s (capped), x wrapped into the box; tau in s. Then,
    /// with `conserveVolume`, offset every non-wall density by volumeDensityOffset. Every
    /// calling thread gets the same result.
    ShiftResult apply(ParticleSet& ps, const Box& box, Real tau) const;
    /// The sums made elsewhere: by the fluid's vector pair loop on the steps that shift
    /// (sph::FluidForces::setShiftSums; the same formula on the same pairs, to round-off).
    /// prepareSums sizes them (serially), clearSums zeroes [begin, end) (any thread); apply
    /// then reads them.
    void prepareSums(std::size_t n);
    void clearSums(std::size_t begin, std::size_t end);
    Real* sxData() noexcept { return sx_.data(); }
    Real* syData() noexcept { return sy_.data(); }
    /// The sums (1/m) of the last computeSums or pair loop.
    const std::vector<Real>& sx() const noexcept { return sx_; }
    const std::vector<Real>& sy() const noexcept { return sy_; }
    /// 1/W(dx), the pair weight's normalisation.
    Real inverseWdx() const noexcept { return invWdx_; }
    /// One call of both (the Simulation's step phase).
    ShiftResult shift(ParticleSet& ps, const neighbor::StripList& list, Real tau) {
        computeSums(ps, list);
        return apply(ps, list.box(), tau);
    }
    const std::vector<Real>& sumX() const noexcept { return sx_; }
    const std::vector<Real>& sumY() const noexcept { return sy_; }

private:
    ShiftingParams params_;
    CubicSpline2D kernel_;
    Real invWdx_;
    std::vector<Real> sx_, sy_, vol_;
    mutable std::vector<Real> sums_;           ///< apply's: the volume sums per chunk
    mutable std::vector<std::size_t> capped_;  ///< apply's: capped shifts per chunk
};

}  // namespace rbcsph::sph
