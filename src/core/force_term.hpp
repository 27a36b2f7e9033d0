#pragma once
/// \file The interface of an extra force acting on some particles (e.g. the membrane, in the
/// coupling module), called by Simulation after the SPH pair terms. It ADDS to ax, ay (m/s^2).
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

class ForceTerm {
public:
    virtual ~ForceTerm() = default;
    virtual std::string_view name() const = 0;
    virtual void addForces(const ForceContext& ctx) = 0;
    /// The largest stable time step this term allows (s); infinity if it sets none.
    virtual Real stableTimeStep(const ParticleSet& ps) const = 0;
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
