#pragma once
/// \file Particles laid in a vessel (docs/geometry.md): wall particles in layers as deep as the
/// kernel's support, about dx apart, with no gap at corners or in concave parts, and the fluid
/// filling the rest.
///
/// Two layouts, compared on Taylor-Couette flow and a stenosis (docs/geometry.md, "Choosing the
/// layout"):
///  - fitted: the k-th wall layer is the level set {signed distance = -(k + 1/2) dx} of all the
///    walls together (so corners, concave parts and bodies close to each other need no special
///    case), traced by marching squares on a grid of dx/2, projected onto the exact level set and
///    sampled every ~dx of its length; each particle stands for (its share of the length) x dx.
///    The fluid's first `fluidLayers` layers are the level sets +(k + 1/2) dx, laid the same way
///    (the fluid starts half a spacing from every wall, as it does on a lattice beside a plate
///    on a lattice line: Adami 2012's extrapolation puts the no-slip surface midway between the
///    fluid and the first wall layer, and a wider gap slips), then the lattice sites at least
///    fluidLayers dx from every wall; where the layers meet the lattice, the uneven particles
///    are packed (relaxed) and every fluid particle's area set to tile the fluid.
///  - lattice: the sites (i + 1/2, j + 1/2) dx of one lattice: fluid where the signed distance
///    is >= 0, walls where -layers dx <= signed distance < 0; each stands for dx^2 (a staircase
///    along curved walls).
#include <span>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "geometry/walls.hpp"

namespace rbcsph::geometry {

enum class WallLayout { Fitted, Lattice };
/// "fitted", "lattice".
WallLayout wallLayoutFromName(const std::string& name);
const char* wallLayoutName(WallLayout layout) noexcept;

/// One particle as laid.
struct Site {
    Vec2 r;         ///< position (m), x inside the domain when periodic
    Real area = 0;  ///< the area it stands for (m^2 per unit depth): its mass is rho0 * area
};

struct LaidParticles {
    std::vector<Site> fluid;  ///< inside the domain, in the fluid
    std::vector<Site> walls;  ///< in the solids, within `region`
};

/// The particles of a vessel at spacing dx: `wallLayers` layers of wall particles in the solids
/// of `walls` within `region` (the domain widened by the walls' depth; periodic along x as the
/// domain), and the fluid in the domain (fitted: its first `fluidLayers` layers along the
/// walls, packed with the kernel of smoothing length h for `relaxIterations`). Deterministic.
LaidParticles layParticles(const Walls& walls, const Box& region, Real dx, int wallLayers, int fluidLayers,
                           WallLayout layout, Real h = 0, int relaxIterations = 0);

/// The sites (x0 + (i + 1/2) dx, y0 + (j + 1/2) dx) of the lattice filling the domain, in
/// row-major order (j outer), whose signed distance is at least `clearance` (m, to 1e-6 dx: a
/// site on a lattice line as far from a plate as the clearance is kept): the fluid.
std::vector<Vec2> fluidSites(const Walls& walls, Real dx, Real clearance);

/// For each of `points`, whether one of `targets` lies within `radius` (periodic along x as
/// `box`): the wall particles within reach of the fluid.
std::vector<char> withinReach(std::span<const Vec2> points, std::span<const Vec2> targets, Real radius, const Box& box);

}  // namespace rbcsph::geometry
