#include "membrane/ring_energy.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rbcsph::membrane {

Real signedArea(std::span<const Vec2> ring) noexcept {
    const std::size_t n = ring.size();
    Real twice = 0;
    for (std::size_t i = 0; i < n; ++i) twice += cross(ring[i], ring[(i + 1) % n]);
    return Real(0.5) * twice;
}

Real perimeter(std::span<const Vec2> ring) noexcept {
    const std::size_t n = ring.size();
    Real p = 0;
    for (std::size_t i = 0; i < n; ++i) p += norm(ring[(i + 1) % n] - ring[i]);
    return p;
}

namespace {

/// Area gradient at particle i given its neighbours: ds/dr_i = ((y+ - y-)/2, -(x+ - x-)/2).
inline Vec2 areaGradient(Vec2 prev, Vec2 next) noexcept {
    const Vec2 d = next - prev;
    return {Real(0.5) * d.y, Real(-0.5) * d.x};
}

/// The one loop over the ring. Each flag selects a term; forces may be empty (energies only).
template <bool kForces>
Energies ringLoop(std::span<const Vec2> ring, const MembraneParams& p, bool stretch, bool bend,
                  bool area, std::span<Vec2> forces) {
    const std::size_t n = ring.size();
    RBCSPH_CHECK_GE(n, std::size_t{3});
    if constexpr (kForces) RBCSPH_CHECK_EQ(forces.size(), n);
    Energies e;
    const Real s = area ? signedArea(ring) : Real(0);
    if (area) e.area = areaEnergy(s, p.ks, p.se);
    const Real dEds = area ? areaEnergyDerivative(s, p.ks, p.se) : Real(0);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t im = (i == 0) ? n - 1 : i - 1;
        const std::size_t ip = (i + 1 == n) ? 0 : i + 1;
        if (stretch) {
            const SpringTerm t = stretchSpring(ring[i], ring[ip], p.kl, p.l0);
            e.stretch += t.energy;
            if constexpr (kForces) {
                forces[ip] += t.forceOnB;
                forces[i] -= t.forceOnB;
            }
        }
        if (bend) {
            const BendTerm t = bendAngle(ring[im], ring[i], ring[ip], p.kb);
            e.bend += t.energy;
            e.clampedAngles += t.clamped ? 1 : 0;
            if constexpr (kForces) {
                forces[im] += t.forcePrev;
                forces[ip] += t.forceNext;
                forces[i] -= t.forcePrev + t.forceNext;
            }
        }
        if constexpr (kForces) {
            if (area) forces[i] -= dEds * areaGradient(ring[im], ring[ip]);
        }
    }
    return e;
}

}  // namespace

Energies addForces(std::span<const Vec2> ring, const MembraneParams& params,
                   std::span<Vec2> forces) {
    return ringLoop<true>(ring, params, true, true, true, forces);
}

Energies computeEnergies(std::span<const Vec2> ring, const MembraneParams& params) {
    return ringLoop<false>(ring, params, true, true, true, {});
}

Real addTermForces(std::span<const Vec2> ring, const MembraneParams& params, Term term,
                   std::span<Vec2> forces) {
    const Energies e = ringLoop<true>(ring, params, term == Term::Stretch, term == Term::Bend,
                                      term == Term::Area, forces);
    return e.total();
}

Real maxForce(std::span<const Vec2> forces) noexcept {
    Real m2 = 0;
    for (const Vec2& f : forces) m2 = std::max(m2, norm2(f));
    return std::sqrt(m2);
}

Real rmsForce(std::span<const Vec2> forces) noexcept {
    if (forces.empty()) return 0;
    Real s = 0;
    for (const Vec2& f : forces) s += norm2(f);
    return std::sqrt(s / static_cast<Real>(forces.size()));
}

}  // namespace rbcsph::membrane
