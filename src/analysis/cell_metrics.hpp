#pragma once
/// \file Observables of one cell in a flow (issue 4): centroid, velocity, area, perimeter,
/// principal axes, inclination, the tagged particle's angles, deformation index, parachute
/// measures, fluid on the wrong side of the membrane, cytoplasm rotation.
///
/// Principal axes are those of the enclosed area's second moments about its centroid
/// (`polygonMajorAxisAngle`: the shape's, whatever the spacing of the membrane particles);
/// u runs along the major axis, s along the minor one. The tracker keeps the major-axis sign
/// continuous in time so that angles can be unwrapped.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace rbcsph::analysis {

struct CellMetrics {
    Vec2 centroid;             ///< area centroid, unwrapped along x (m)
    Vec2 velocity;             ///< mean membrane-particle velocity (m/s)
    Real area = 0;             ///< enclosed area (m^2)
    Real perimeter = 0;        ///< (m)
    Real length = 0;           ///< extent along the major axis (m)
    Real width = 0;            ///< extent along the minor axis (m)
    Real inclination = 0;      ///< angle of the major axis to +x, in (-pi/2, pi/2] (rad)
    Real taggedMaterialAngle = 0;  ///< phi = atan2(s0/a2, u0/a1) of particle 0 (rad), REFERENCES.md 4
    Real taggedPolarAngle = 0;     ///< atan2 of particle 0 about the centroid, lab frame (rad)
    Real deformationIndex = 0; ///< (L - W)/(L + W) (1)
    Real rearDepth = 0;        ///< along +x: x where the rear crosses the axis minus the rearmost x (m)
    Real frontDepth = 0;       ///< frontmost x minus x where the front crosses the axis (m)
    Real symmetryError = 0;    ///< mean distance of the mirrored outline (about y = axis) to the outline / length (1)
    int wrongSide = 0;         ///< plasma particles inside + cytoplasm particles outside the membrane
    Real cytoplasmRotation = 0;  ///< sum m r x (v - V) / sum m r^2 over cytoplasm (rad/s), r from the centroid
    Real membraneRotation = 0;   ///< the same over membrane particles (rad/s)
};

class CellTracker {
public:
    /// The cell's membrane: ids [firstId, firstId + n); axisY: the channel axis for the
    /// parachute and symmetry measures (m).
    CellTracker(std::int64_t firstId, std::size_t n, Real axisY) : firstId_(firstId), n_(n), axisY_(axisY) {}
    /// The axis of a vessel whose walls are not a flat channel: axisAt(centroid) is the y of the
    /// axis at the cell (e.g. the middle of the fluid across the vertical line through it).
    void setAxis(std::function<Real(Vec2)> axisAt) { axisAt_ = std::move(axisAt); }
    /// The axis y of the last measurement (m).
    Real lastAxisY() const noexcept { return lastAxis_; }

    CellMetrics measure(const ParticleSet& ps, const Box& box, const std::vector<std::uint32_t>& indexOfId);
    /// Major-axis direction of the last measurement (for checkpoints) and its restore.
    Vec2 axisDirection() const noexcept { return axisDir_; }
    void setAxisDirection(Vec2 e) noexcept { axisDir_ = e; }
    /// The ring as last measured (unwrapped, m), for outlines.
    const std::vector<Vec2>& ring() const noexcept { return ring_; }

private:
    std::int64_t firstId_;
    std::size_t n_;
    Real axisY_;
    std::function<Real(Vec2)> axisAt_;
    Real lastAxis_ = 0;
    std::vector<Vec2> ring_;
    Vec2 axisDir_{0, 0};  ///< previous major-axis direction (unit), for sign continuity
};

}  // namespace rbcsph::analysis
