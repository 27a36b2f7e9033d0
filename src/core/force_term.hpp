#pragma once
/// \file The interface of an extra force acting on some particles (e.g. the membrane, in the
/// coupling module): its accelerations (m/s^2) are ADDED to ax, ay after the SPH pair terms.
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace rbcsph {

/// What a force term sees: the particles, the box and the index of each particle id (ids are
/// 0..N-1; indices change when particles are reordered).
struct ForceContext {
    ParticleSet& particles;
    const Box& box;
    const std::vector<std::uint32_t>& indexOfId;
    Real time;
};

/// An acceleration a force term adds to one particle (m/s^2).
struct AddedAcceleration {
    std::uint32_t index;
    Real ax, ay;
};

class ForceTerm {
public:
    virtual ~ForceTerm() = default;
    virtual std::string_view name() const = 0;
    /// The term's accelerations on the current state, appended to `out` in the order they are
    /// to be added (a particle may come more than once). Reads the particles (positions,
    /// masses, ids) but never their rates (ax, ay, drho), so that it can run while the pair
    /// sums are made: sim::Simulation::step runs it on one thread beside them and adds the list
    /// in its second kick's pass (the same additions, in the same order, as addForces).
    virtual void accelerations(const ForceContext& ctx, std::vector<AddedAcceleration>& out) = 0;
    /// accelerations() added to ax, ay in their order (serial code: the initial state, tests).
    void addForces(const ForceContext& ctx) {
        scratch_.clear();
        accelerations(ctx, scratch_);
        for (const AddedAcceleration& a : scratch_) {
            ctx.particles.ax[a.index] += a.ax;
            ctx.particles.ay[a.index] += a.ay;
        }
    }
    /// The largest stable time step this term allows (s); infinity if it sets none.
    virtual Real stableTimeStep(const ParticleSet& ps) const = 0;

private:
    std::vector<AddedAcceleration> scratch_;
};

/// Positions of the ring of particles with ids [firstId, firstId + n), in id order, unwrapped
/// across the periodic x boundary so that consecutive points are minimum images of each other
/// (the first particle keeps its wrapped position).
inline void gatherRing(const ParticleSet& ps, const Box& box, const std::vector<std::uint32_t>& indexOfId,
                       std::int64_t firstId, std::size_t n, std::vector<Vec2>& out) {
    out.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t i = indexOfId[static_cast<std::size_t>(firstId) + k];
        const Vec2 r = ps.pos(i);
        out[k] = k == 0 ? r : out[k - 1] + box.minimumImage(r - out[k - 1]);
    }
}

}  // namespace rbcsph
