/// \file rbcsph.membrane: the ring model alone (src/membrane): parameters and presets, energies
/// and forces of a ring given as an (n, 2) array, shape metrics, rest-shape relaxation.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "membrane/membrane_params.hpp"
#include "membrane/relax.hpp"
#include "membrane/ring_energy.hpp"
#include "membrane/ring_shape.hpp"
#include "bindings.hpp"

namespace rbcsph::python {

namespace {

namespace mb = membrane;
using Array = py::array_t<Real, py::array::c_style | py::array::forcecast>;

/// An (n, 2) array of positions (m) as a ring; InputError for another shape, fewer than 3
/// points, non-finite values or two neighbours that coincide (the energies' preconditions).
std::vector<Vec2> ringOf(const Array& a, const char* what) {
    if (a.ndim() != 2 || a.shape(1) != 2)
        throw UserError(std::string(what) + ": expected an (n, 2) array of positions (m), got shape " +
                        py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))))
                            .cast<std::string>());
    const auto n = static_cast<std::size_t>(a.shape(0));
    if (n < 3) throw UserError(std::string(what) + ": a ring needs at least 3 points, got " + std::to_string(n));
    const auto r = a.unchecked<2>();
    std::vector<Vec2> ring(n);
    for (std::size_t i = 0; i < n; ++i) {
        ring[i] = {r(static_cast<py::ssize_t>(i), 0), r(static_cast<py::ssize_t>(i), 1)};
        if (!std::isfinite(ring[i].x) || !std::isfinite(ring[i].y))
            throw UserError(std::string(what) + ": point " + std::to_string(i) + " is not finite");
    }
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 d = ring[(i + 1) % n] - ring[i];
        if (d.x == 0 && d.y == 0)
            throw UserError(std::string(what) + ": points " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
                            " coincide");
    }
    return ring;
}

py::array_t<Real> arrayOf(const std::vector<Vec2>& v) {
    py::array_t<Real> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
    auto w = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < v.size(); ++i) {
        w(static_cast<py::ssize_t>(i), 0) = v[i].x;
        w(static_cast<py::ssize_t>(i), 1) = v[i].y;
    }
    return a;
}

py::dict energies(const mb::Energies& e) {
    py::dict d;
    d["stretch"] = e.stretch;
    d["bend"] = e.bend;
    d["area"] = e.area;
    d["total"] = e.total();
    d["clamped_angles"] = e.clampedAngles;
    return d;
}

py::dict result(const mb::RelaxResult& r) {
    py::dict d;
    d["ring"] = arrayOf(r.ring);
    d["energies"] = energies(r.energies);
    d["max_force"] = r.maxForce;
    d["rms_force"] = r.rmsForce;
    d["converged"] = r.converged;
    d["evaluations"] = r.evaluations;
    d["restarts"] = r.restarts;
    return d;
}

mb::MinimiseOptions options(Real forceTolerance, long long maxEvaluations) {
    if (!(forceTolerance > 0)) throw UserError("force_tolerance must be > 0");
    if (maxEvaluations < 1) throw UserError("max_evaluations must be >= 1");
    mb::MinimiseOptions o;
    o.forceTolerance = forceTolerance;
    o.maxEvaluations = maxEvaluations;
    o.recordHistory = false;
    return o;
}

}  // namespace

void bindMembrane(py::module_& m) {
    py::module_ mm = m.def_submodule(
        "membrane",
        "The membrane model alone (paper section 2.1, docs/membrane.md): a closed ring of springs with "
        "stretching, bending and area energies. Rings are (n, 2) arrays of positions (m) in ring order, "
        "counter-clockwise; energies are J/m and forces N/m (per unit depth).");

    py::class_<mb::MembraneParams>(mm, "Params", "The constants of the energies (SI, per unit depth).")
        .def(py::init([](Real kl, Real kb, Real ks, Real l0, Real se) { return mb::MembraneParams{kl, kb, ks, l0, se}; }),
             py::arg("kl"), py::arg("kb"), py::arg("ks"), py::arg("l0"), py::arg("se"))
        .def_static(
            "from_preset",
            [](const std::string& preset, int n, Real radius, Real areaFraction) {
                if (n < 3) throw UserError("from_preset: n = " + std::to_string(n) + " (expected >= 3)");
                if (!(radius > 0)) throw UserError("from_preset: radius must be > 0");
                if (!(areaFraction > 0 && areaFraction <= 1)) throw UserError("from_preset: area_fraction must be in (0, 1]");
                return mb::makeParams(mb::presetByName(preset), n, radius, areaFraction);
            },
            py::arg("preset") = "section-2.1", py::arg("n") = mb::kPaperParticles, py::arg("radius") = mb::kPaperRadius,
            py::arg("area_fraction") = mb::kPaperAreaFraction,
            "A preset's constants for a ring of n particles on a circle of `radius` (m) with target area "
            "area_fraction * pi radius^2, rescaled so that the continuum moduli stay the paper's (as a case's "
            "[membrane] does).")
        .def_readwrite("kl", &mb::MembraneParams::kl, "stretching constant Kl (J/m), eq. 1")
        .def_readwrite("kb", &mb::MembraneParams::kb, "bending constant Kb (J/m), eq. 2")
        .def_readwrite("ks", &mb::MembraneParams::ks, "area penalty Ks (J/m), eq. 3")
        .def_readwrite("l0", &mb::MembraneParams::l0, "spring rest length (m)")
        .def_readwrite("se", &mb::MembraneParams::se, "target enclosed area (m^2)")
        .def_property_readonly("bending_rigidity", &mb::MembraneParams::bendingRigidity, "kappa = Kb l0 / 4 (J)")
        .def_property_readonly("stretch_modulus", &mb::MembraneParams::stretchModulus, "Kl / l0 (N/m)")
        .def("__repr__", [](const mb::MembraneParams& p) {
            char s[200];
            std::snprintf(s, sizeof s, "Params(kl=%.6g, kb=%.6g, ks=%.6g, l0=%.6g, se=%.6g)", p.kl, p.kb, p.ks, p.l0,
                          p.se);
            return std::string(s);
        });

    mm.def("preset_names", &mb::presetNames, "The presets' names, as case files use them.");
    mm.def(
        "preset",
        [](const std::string& name) {
            const mb::Stiffness s = mb::presetByName(name);
            py::dict d;
            d["kl"] = s.kl;
            d["kb"] = s.kb;
            d["ks"] = s.ks;
            return d;
        },
        py::arg("name"), "A preset's constants as published, for the paper's ring (N = 88, R0 = 2.8 um).");
    mm.def(
        "energies", [](const Array& ring, const mb::MembraneParams& p) { return energies(mb::computeEnergies(ringOf(ring, "energies"), p)); },
        py::arg("ring"), py::arg("params"), "E_l, E_b, E_s and their total (J/m), eqs. 1-4.");
    mm.def(
        "forces",
        [](const Array& ring, const mb::MembraneParams& p) {
            const auto r = ringOf(ring, "forces");
            std::vector<Vec2> f(r.size());
            mb::addForces(r, p, f);
            return arrayOf(f);
        },
        py::arg("ring"), py::arg("params"), "F_i = -dE/dr_i (N/m) as an (n, 2) array, eq. 5.");
    mm.def(
        "measure_shape",
        [](const Array& ring) {
            const mb::ShapeMetrics s = mb::measureShape(ringOf(ring, "measure_shape"));
            py::dict d;
            d["length"] = s.length;
            d["rim_thickness"] = s.rimThickness;
            d["centre_thickness"] = s.centreThickness;
            d["area"] = s.area;
            d["perimeter"] = s.perimeter;
            d["reduced_area"] = s.reducedArea;
            d["centroid"] = py::make_tuple(s.centroid.x, s.centroid.y);
            d["major_axis_angle"] = s.majorAxisAngle;
            return d;
        },
        py::arg("ring"), "Shape metrics in the ring's principal axes (m, m^2, rad).");
    mm.def(
        "circle", [](int n, Real radius) {
            if (n < 3 || !(radius > 0)) throw UserError("circle: expected n >= 3 and radius > 0");
            return arrayOf(mb::makeCircle(n, radius));
        },
        py::arg("n") = mb::kPaperParticles, py::arg("radius") = mb::kPaperRadius,
        "n points on a circle (counter-clockwise, point 0 on +x).");
    mm.def(
        "relax",
        [](const Array& ring, const mb::MembraneParams& p, Real forceTolerance, long long maxEvaluations) {
            std::vector<Vec2> start = ringOf(ring, "relax");
            const auto o = options(forceTolerance, maxEvaluations);
            mb::RelaxResult r;
            {
                py::gil_scoped_release nogil;
                r = mb::minimiseEnergy(std::move(start), p, o);
            }
            return result(r);
        },
        py::arg("ring"), py::arg("params"), py::arg("force_tolerance") = 1e-6, py::arg("max_evaluations") = 400000,
        "Minimise E from this ring (L-BFGS) until max |F| <= force_tolerance * Kb/l0. Returns a dict: ring, "
        "energies, max_force, rms_force, converged, evaluations, restarts.");
    mm.def(
        "rest_shape",
        [](const mb::MembraneParams& p, int n, Real radius) {
            if (n < 3 || !(radius > 0)) throw UserError("rest_shape: expected n >= 3 and radius > 0");
            mb::RelaxResult r;
            {
                py::gil_scoped_release nogil;
                r = mb::makeRestShape(p, n, radius);
            }
            return result(r);
        },
        py::arg("params"), py::arg("n") = mb::kPaperParticles, py::arg("radius") = mb::kPaperRadius,
        "The rest shape as a case computes it: a circle of n points with a 1 % mode-2 break, relaxed; centred "
        "at the origin, major axis along x. Returns the same dict as relax().");
}

}  // namespace rbcsph::python
