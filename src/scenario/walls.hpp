#pragma once
/// \file The walls of a scene given as solid bodies ([[wall]] tables, docs/cases.md and
/// docs/geometry.md): their keys read and checked, and the geometry::Walls they make. A case
/// without [[wall]] keeps the [walls] plates of the channel (channel.cpp), unchanged.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/layers.hpp"
#include "geometry/walls.hpp"
#include "io/config.hpp"

namespace rbcsph::scenario {

/// One [[wall]] table (SI units); only the keys of its shape are read.
struct WallSpec {
    std::string key;     ///< "wall[k]", for messages
    std::string shape;   ///< "plate", "circle", "stenosis", "polygon"
    std::string solid;   ///< plate: "below" | "above"; circle, polygon: "inside" | "outside"
    // plate
    Real y = 0;          ///< m
    Real velocity = 0;   ///< m/s along +x
    // circle
    Vec2 centre;         ///< m
    Real radius = 0;     ///< m
    Real angularVelocity = 0;  ///< rad/s, counter-clockwise
    // stenosis
    Real centreX = 0, length = 0;  ///< m
    Real severity = 0;   ///< 1 - throat gap / domain.width
    // polygon
    std::filesystem::path file;   ///< absolute
    std::vector<Vec2> outline;    ///< as read (m)
};

/// The walls of a case: the bodies, and how their particles are laid.
struct WallsSpec {
    std::vector<WallSpec> bodies;
    geometry::WallLayout layout = geometry::WallLayout::Fitted;  ///< walls.layout (geometry/layers.hpp)
    int relaxIterations = 100;  ///< walls.relax_iterations: packing where the fitted fluid's layers meet its lattice
};

/// Read the [[wall]] tables and walls.layout (before cfg.finish()),
/// the polygon outlines included (a file that is not a simple polygon is refused). The domain
/// is [0, length) x [0, width], periodic along x or not. Throws UserError.
WallsSpec readWallKeys(io::Config& cfg, Real length, Real width, bool periodic);

/// The geometry of the walls in the domain [0, length) x [0, width].
std::shared_ptr<const geometry::Walls> makeWalls(const WallsSpec& w, Real length, Real width, bool periodic);

/// Cross-key checks of the walls (after cfg.finish()): each body inside the box; then, on the
/// fluid lattice of spacing dx, that the walls leave fluid, and that no fluid meets the box's
/// edge without a wall in between (the y edges; the x edges of a closed box). Throws UserError.
void checkWalls(const io::Config& cfg, const WallsSpec& w, const geometry::Walls& walls, Real spacing, Real support);

/// The largest surface speed of the walls (m/s): plates' speeds, circles' |omega| R.
Real largestWallSpeed(const WallsSpec& w);

/// A flat channel along x between walls at y0 and y0 + width, sliding at their speeds.
struct FlatChannel {
    Real y0 = 0, width = 0;
    Real bottomVelocity = 0, topVelocity = 0;  ///< m/s along x
};
/// Whether the walls (any shapes: plates, polygons, a stenosis of severity 0) bound a single
/// flat channel along a periodic x, found by probing the fluid along vertical lines; `dx` sets
/// the tolerance (1e-6 dx).
std::optional<FlatChannel> flatChannel(const geometry::Walls& walls, Real dx);

/// Fluid between two concentric circles, the inner solid inside, the outer solid outside
/// (Taylor-Couette), with their angular velocities.
struct Annulus {
    Vec2 centre;
    Real r1 = 0, r2 = 0;          ///< m
    Real omega1 = 0, omega2 = 0;  ///< rad/s, counter-clockwise
};
std::optional<Annulus> annulus(const WallsSpec& w);

}  // namespace rbcsph::scenario
