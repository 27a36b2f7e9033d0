#pragma once
/// \file Binned velocity profile across a channel and its error against a reference.
#include <functional>
#include <vector>

#include "core/particles.hpp"

namespace rbcsph::analysis {

struct Profile {
    std::vector<Real> y;      ///< bin centres (m), or the particles' mean position in the bin (BinAt::Mean)
    std::vector<Real> vx;     ///< mean x-velocity of the fluid particles in the bin (m/s)
    std::vector<int> count;   ///< particles per bin
};

/// Where a bin's value is compared with a reference: its centre (a lattice row in each bin), or
/// the mean position of its particles (particles not on the bins' rows, e.g. along a curved or
/// offset wall: the bin centre would be off by up to half a bin).
enum class BinAt { Centre, Mean };

/// Bin the x-velocity of particles of `phase` between y0 and y1 into `bins` equal bins.
Profile binVelocityX(const ParticleSet& ps, Phase phase, Real y0, Real y1, int bins, BinAt at = BinAt::Centre);

struct ProfileError {
    Real l2 = 0;    ///< sqrt(mean over bins of (v - v_ref)^2) / scale
    Real linf = 0;  ///< max over bins |v - v_ref| / scale
};
/// Errors of a profile against reference(y), relative to `scale` (e.g. the peak speed).
ProfileError profileError(const Profile& p, const std::function<Real(Real)>& reference, Real scale);

}  // namespace rbcsph::analysis
