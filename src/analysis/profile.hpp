#pragma once
/// \file Binned velocity profile across a channel and its error against a reference.
#include <functional>
#include <vector>

#include "core/particles.hpp"

namespace rbcsph::analysis {

struct Profile {
    std::vector<Real> y;      ///< bin centres (m)
    std::vector<Real> vx;     ///< mean x-velocity of the fluid particles in the bin (m/s)
    std::vector<int> count;   ///< particles per bin
};

/// Bin the x-velocity of particles of `phase` between y0 and y1 into `bins` equal bins.
Profile binVelocityX(const ParticleSet& ps, Phase phase, Real y0, Real y1, int bins);

struct ProfileError {
    Real l2 = 0;    ///< sqrt(mean over bins of (v - v_ref)^2) / scale
    Real linf = 0;  ///< max over bins |v - v_ref| / scale
};
/// Errors of a profile against reference(y), relative to `scale` (e.g. the peak speed).
ProfileError profileError(const Profile& p, const std::function<Real(Real)>& reference, Real scale);

}  // namespace rbcsph::analysis
