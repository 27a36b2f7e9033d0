#include "coupling/membrane_forces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace rbcsph::coupling {

namespace {

/// box.minimumImage(d), bit for bit, without its division and rounding call where |d.x| <
/// lx/4 (consecutive ring particles away from the periodic seam): there nearbyint(d.x/lx) is
/// +-0 and the image d.x - lx (+-0) is d.x + 0 (which also turns -0 into +0, as it does).
inline Vec2 ringStepImage(const Box& box, Real quarterLx, Vec2 d) noexcept {
    if (box.periodic && std::fabs(d.x) < quarterLx) return {d.x + 0.0, d.y};
    return box.minimumImage(d);
}

}  // namespace

Real membraneStiffnessMax(const membrane::MembraneParams& p, std::size_t n) noexcept {
    return 4 * (p.kl + p.kb) / (p.l0 * p.l0) + p.ks * static_cast<Real>(n) * p.l0 * p.l0 / (p.se * p.se);
}

MembraneForces::MembraneForces(std::vector<Ring> rings)
    : rings_(std::move(rings)), start_{0}, energies_(rings_.size()), clamped_(rings_.size(), 0) {
    for (const Ring& r : rings_) {
        RBCSPH_CHECK_GE(r.n, std::size_t{3});
        RBCSPH_CHECK_GE(r.firstId, std::int64_t{0});
        start_.push_back(start_.back() + r.n);
    }
    index_.resize(start_.back());
    pos_.resize(start_.back());
    force_.resize(start_.back());
}

void MembraneForces::accelerations(const ForceContext& ctx, std::vector<AddedAcceleration>& out) {
    const auto& ps = ctx.particles;
    const Box& box = ctx.box;
    // Gather: every ring's particles, ring after ring, each unwrapped across the periodic x
    // boundary from its first particle (gatherRing's positions, bit for bit).
    const Real quarterLx = 0.25 * box.lx();
    for (std::size_t k = 0; k < rings_.size(); ++k) {
        const std::size_t s0 = start_[k], id0 = static_cast<std::size_t>(rings_[k].firstId);
        for (std::size_t j = 0; j < rings_[k].n; ++j) {
            const std::uint32_t i = ctx.indexOfId[id0 + j];
            const std::size_t s = s0 + j;
            index_[s] = i;
            const Vec2 r = ps.pos(i);
            pos_[s] = j == 0 ? r : pos_[s - 1] + ringStepImage(box, quarterLx, r - pos_[s - 1]);
        }
    }
    // Each ring's forces on its slice.
    std::fill(force_.begin(), force_.end(), Vec2{});
    const std::span<const Vec2> pos(pos_);
    const std::span<Vec2> force(force_);
    for (std::size_t k = 0; k < rings_.size(); ++k) {
        const std::size_t s0 = start_[k], n = rings_[k].n;
        energies_[k] = membrane::addForces(pos.subspan(s0, n), rings_[k].params, force.subspan(s0, n));
        clamped_[k] += energies_[k].clampedAngles;
    }
    // F_i / m_i for each particle's acceleration (one ring's force each).
    for (std::size_t s = 0; s < index_.size(); ++s) {
        const std::uint32_t i = index_[s];
        out.push_back({i, force_[s].x / ps.mass[i], force_[s].y / ps.mass[i]});
    }
}

namespace {

/// The lightest membrane particle's mass (kg/m); infinity if there is none.
Real lightestMembrane(const ParticleSet& ps) noexcept {
    Real mmin = std::numeric_limits<Real>::infinity();
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.phaseOf(i) == Phase::Membrane) mmin = std::min(mmin, ps.mass[i]);
    return mmin;
}

Real ringTimeStep(const MembraneForces::Ring& r, Real mmin) noexcept {
    return 0.5 / std::sqrt(membraneStiffnessMax(r.params, r.n) / mmin);
}

}  // namespace

Real MembraneForces::stableTimeStep(const ParticleSet& ps, std::size_t k) const {
    return ringTimeStep(rings_.at(k), lightestMembrane(ps));
}

Real MembraneForces::stableTimeStep(const ParticleSet& ps) const {
    const Real mmin = lightestMembrane(ps);
    Real dt = std::numeric_limits<Real>::infinity();
    for (const Ring& r : rings_) dt = std::min(dt, ringTimeStep(r, mmin));
    return dt;
}

}  // namespace rbcsph::coupling
