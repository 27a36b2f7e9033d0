#pragma once
/// \file The quality of the particle discretisation (issue 17): is the fluid still a sound
/// particle distribution, without clumps, voids or density drift?
///
/// Measured over a state, with a cell list of the current positions (cutoff = the kernel
/// support 2h; `sim::Simulation::cells()`), in units of the lattice spacing dx:
///
/// - **nearest-neighbour distance** of every fluid particle (plasma and cytoplasm): the
///   distance to the nearest other particle of any phase (fluid, membrane or wall: a fluid
///   particle on top of a membrane or wall particle is as much a clump as two fluid particles
///   together); its minimum, 1st percentile and median. Membrane particles are neighbours but
///   are not measured themselves (their spacing is the springs' length, docs/membrane.md).
///   A particle with nothing within the support reads 2h.
/// - **largest empty disc** in the fluid: the largest distance from a point of the fluid
///   region to its nearest particle. The fluid region is the set of points whose nearest
///   particle within the support is a non-wall particle (plasma, cytoplasm, membrane): no
///   channel width, no wall shape, no box side is assumed, so walls of any shape and closed
///   boxes are measured the same way. Points with no particle within 2h are left out, so
///   the largest value reported is 2h. Found by branch and bound on squares over the box
///   (the distance to the nearest particle has slope at most 1): the value returned is
///   within `kEmptyDiscTolerance` dx below the exact maximum over the region.
/// - **density deviation** |rho/rho0 - 1| per phase (plasma, cytoplasm, membrane): its 99th
///   percentile and maximum, and the mean of rho/rho0 - 1 (signed: a drift of the whole
///   phase shows there).
///
/// Percentiles interpolate linearly between order statistics (numpy's default), so the
/// numbers compare with `../shared/tools/frame_quality.py`.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "neighbor/cell_list.hpp"

namespace rbcsph::analysis {

/// The largest empty disc is found to within this many dx below its exact value.
inline constexpr Real kEmptyDiscTolerance = 0.01;

/// The issue-17 thresholds: what a sound discretisation keeps to at every frame.
struct DiscretisationThresholds {
    Real nnP1Min = 0.7;         ///< nearest-neighbour distance, 1st percentile, at least (dx)
    Real nnMin = 0.5;           ///< nearest-neighbour distance, minimum, at least (dx)
    Real emptyDiscMax = 1.5;    ///< largest empty disc, at most (dx)
    Real densityP99Max = 0.01;  ///< |rho/rho0 - 1|, 99th percentile, at most (per phase)
    Real densityMaxMax = 0.03;  ///< |rho/rho0 - 1|, maximum, at most (per phase)
};

/// The phases whose density is measured, in this order: plasma, cytoplasm, membrane.
inline constexpr std::array<Phase, 3> kDensityPhases{Phase::Plasma, Phase::Cytoplasm, Phase::Membrane};

struct PhaseDensity {
    std::size_t count = 0;  ///< particles of the phase (0: the numbers below are 0)
    Real p99 = 0;           ///< 99th percentile of |rho/rho0 - 1|
    Real max = 0;           ///< maximum of |rho/rho0 - 1|
    Real mean = 0;          ///< mean of rho/rho0 - 1 (signed)
};

struct DiscretisationQuality {
    std::size_t fluidCount = 0;  ///< plasma + cytoplasm particles measured
    Real nnMin = 0, nnP1 = 0, nnMedian = 0;  ///< nearest-neighbour distance / dx
    Real emptyDisc = 0;                      ///< largest empty disc (radius) / dx
    std::array<PhaseDensity, kDensityPhases.size()> density{};
};

/// Measure a state. `cells` must be built on the current positions of `ps` (any cutoff; the
/// searches reach one cell in every direction). dx: the lattice spacing (m).
DiscretisationQuality measureDiscretisation(const ParticleSet& ps, const neighbor::CellList& cells, Real dx);

/// One short phrase per threshold the state passes ("nn 1st percentile 0.42 dx < 0.7 dx"),
/// empty if it keeps to all of them. Phases without particles are not checked.
std::vector<std::string> thresholdViolations(const DiscretisationQuality& q, const DiscretisationThresholds& t);

/// The worst of two measurements, metric by metric (smallest distances, largest disc and
/// density deviations; the mean deviation with the larger magnitude).
DiscretisationQuality worstOf(const DiscretisationQuality& a, const DiscretisationQuality& b);

/// Linear-interpolation percentile (numpy's default) of v, q in [0, 100]; v is reordered.
/// 0 for an empty v.
Real percentile(std::vector<Real>& v, Real q);

}  // namespace rbcsph::analysis
