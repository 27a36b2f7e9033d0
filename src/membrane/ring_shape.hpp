#pragma once
/// \file Ring construction (circle, mode perturbation, Evans-Fung section), rotation-invariant
/// shape metrics, and reading a ring back from shape.csv.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <utility>
#include <span>
#include <vector>

#include "core/types.hpp"

namespace rbcsph::membrane {

/// n particles on a circle of radius `radius` (m) about `centre`, counter-clockwise, particle 0
/// on the +x axis. Precondition (CHECKed): n >= 3, radius > 0.
std::vector<Vec2> makeCircle(int n, Real radius, Vec2 centre = {});

/// Displace every particle radially (about `centre`) by amplitude * R * cos(mode * phi_i), where
/// R and phi_i are the particle's distance and polar angle: the symmetry-breaking start of the
/// relaxation (mode 2 = an ellipse). amplitude is dimensionless.
void perturbMode(std::span<Vec2> ring, int mode, Real amplitude, Vec2 centre = {});

/// Add an independent uniform random displacement in [-amplitude, amplitude] (m) to each
/// coordinate, from a deterministic generator seeded with `seed`.
void perturbRandom(std::span<Vec2> ring, Real amplitude, std::uint64_t seed);

/// The Evans & Fung (1972) biconcave section (REFERENCES.md section 4) as a closed ring of n
/// points, counter-clockwise, centred at the origin, major axis along x:
///   x = (D/2) cos(phi), y = (D/4) sin(phi) (c0 + c2 cos^2 phi + c4 cos^4 phi)
/// (half-thickness y; with rho = 2r/D = cos phi, sqrt(1 - rho^2) = |sin phi|).
std::vector<Vec2> makeEvansFungSection(int n);

/// Published Evans & Fung (1972) numbers (REFERENCES.md section 4), SI.
struct EvansFung {
    static constexpr Real diameter = 7.82e-6;        ///< m
    static constexpr Real rimThickness = 2.58e-6;    ///< m
    static constexpr Real centreThickness = 0.81e-6; ///< m
    static constexpr Real sectionArea = 13.63e-12;   ///< m^2, mid-plane section
    static constexpr Real sectionPerimeter = 19.27e-6; ///< m
    static constexpr Real c0 = 0.207161;   ///< shape coefficients (1)
    static constexpr Real c2 = 2.002558;
    static constexpr Real c4 = -1.122762;
};

/// Shape metrics measured in the ring's principal axes (rotation- and translation-invariant).
struct ShapeMetrics {
    Real length = 0;          ///< extent along the major axis (m)
    Real rimThickness = 0;    ///< max(rimThicknessA, rimThicknessB) (m)
    Real rimThicknessA = 0;   ///< max thickness across the major axis, u < 0 half (m)
    Real rimThicknessB = 0;   ///< max thickness across the major axis, u > 0 half (m)
    Real centreThickness = 0; ///< thickness across the major axis through the centroid (m)
    Real area = 0;            ///< |enclosed area| (m^2)
    Real perimeter = 0;       ///< (m)
    Real reducedArea = 0;     ///< 4 pi A / P^2 (1); 1 for a circle
    Vec2 centroid;            ///< area centroid (m)
    Real majorAxisAngle = 0;  ///< angle of the major axis to +x, in (-pi/2, pi/2] (rad)
};

/// Metrics of a closed simple polygon. The axes are those of the polygon's area second-moment
/// tensor about its centroid. The thickness at abscissa u (along the major axis) is the extent
/// along the minor axis of the polygon's intersection with the line u = const; being piecewise
/// linear in u it peaks at a vertex abscissa, so the rims are exact maxima over vertices.
ShapeMetrics measureShape(std::span<const Vec2> ring);

/// Rotate the ring about its centroid so that its major axis makes the angle `majorAxisAngle`
/// (rad) with +x, and translate the centroid to `centre`.
std::vector<Vec2> alignShape(std::span<const Vec2> ring, Real majorAxisAngle, Vec2 centre);
/// The same with the major axis along +x (the paper's section 3.2 cell, angle 0) or along +y
/// (section 3.1, angle pi/2).
std::vector<Vec2> alignShape(std::span<const Vec2> ring, bool majorAxisVertical, Vec2 centre);

/// Read a ring from a shape.csv written by `rbcsph relax`: one header line, then "x,y" in m, in
/// ring order. Throws UserError naming the file (and line) for a missing file, a bad number,
/// fewer than 3 points, two neighbouring points that coincide, or a ring around no area
/// (|area| <= 1e-6 perimeter^2).
std::vector<Vec2> loadShape(const std::filesystem::path& file);

}  // namespace rbcsph::membrane

namespace rbcsph::membrane {
/// First pair (i, j), i < j, of non-adjacent springs (spring k joins particles k and k+1 mod N)
/// that cross, or nullopt for a simple polygon. O(N^2); for the run's guard (issue 6).
std::optional<std::pair<std::size_t, std::size_t>> firstSelfIntersection(std::span<const Vec2> ring);
}  // namespace rbcsph::membrane
