/// \file Case and Simulation: a case read and built in this process (scenario::Case, buildScene,
/// makeSimulation, as `rbcsph run` builds it), stepped from Python with the GIL released, its
/// particles as numpy views of the ParticleSet's arrays (no copy), its cells' metrics, frames
/// and checkpoints that carry the resolved case.
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "analysis/cell_metrics.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/vtk_writer.hpp"
#include "bindings.hpp"
#include "scenario/case.hpp"
#include "scenario/run_output.hpp"
#include "scenario/scene.hpp"
#include "simd/target.hpp"

namespace rbcsph::python {

namespace fs = std::filesystem;

namespace {

/// The key of the resolved case in a checkpoint written by Simulation.checkpoint.
constexpr const char* kCaseKey = "case.resolved_toml";

py::object tomlDict(const std::string& text) { return py::module_::import("tomllib").attr("loads")(text); }

/// A numpy view of a particle field: no copy, the Simulation object `owner` kept alive by it.
/// ParticleSet::permute keeps each field's storage, so the view stays valid across steps.
template <class T>
py::array view(std::vector<T>& v, py::handle owner, bool writeable) {
    py::array a(py::dtype::of<T>(), {static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))},
                v.data(), owner);
    if (!writeable) a.attr("flags").attr("writeable") = false;
    return a;
}

py::dict energiesDict(const membrane::Energies& e) {
    py::dict d;
    d["stretch"] = e.stretch;
    d["bend"] = e.bend;
    d["area"] = e.area;
    d["total"] = e.total();
    d["clamped_angles"] = e.clampedAngles;
    return d;
}

/// frames/frame_NNNNNN.vtu listed in run.pvd, as in a run directory.
struct FrameDir {
    explicit FrameDir(const fs::path& dir) : pvd(dir / "run.pvd") {}
    io::PvdWriter pvd;
    int next = 0;
};

}  // namespace

/// A case built and initialised (or restored from a checkpoint), ready to step.
class PySimulation {
public:
    PySimulation(const scenario::Case& c, const io::Checkpoint* ck)
        : scene_(scenario::buildScene(c.spec())), caseText_(c.config().resolvedToml()) {
        if (ck && ck->particles.size() != scene_.particles.size())
            throw UserError("checkpoint: it holds " + std::to_string(ck->particles.size()) +
                            " particles, its case builds " + std::to_string(scene_.particles.size()));
        sim_ = scenario::makeSimulation(scene_, ck ? ck->particles : std::move(scene_.particles), &membranes_);
        if (ck) {
            scenario::restoreSimulation(*sim_, *ck);
        } else {
            // As `rbcsph run` refuses a given dt above the stability limit before the first step.
            const std::string excess =
                scenario::timeStepExcess(scene_.params.dt, scene_.stableTimeStep(), scene_.limiting());
            if (!excess.empty() && c.spec().channel.checkStability) throw scenario::timeStepGuardError(excess);
            sim_->initialise();
        }
        for (const auto& cell : scene_.cells)
            trackers_.emplace_back(cell.firstId, cell.membraneCount, 0.5 * c.spec().channel.width);
    }

    sim::Simulation& sim() { return *sim_; }
    const scenario::Scene& scene() const { return scene_; }
    const std::string& caseText() const { return caseText_; }

    /// n steps with the GIL released, Python's signals looked at every few ms: Ctrl-C raises
    /// KeyboardInterrupt between two steps, the state that of the last complete step.
    void step(long long n) {
        if (n < 0) throw UserError("step: n = " + std::to_string(n) + " (expected >= 0)");
        // The GIL is released while stepping: refuse a second thread stepping the same simulation.
        if (busy_.exchange(true)) throw std::runtime_error("Simulation.step: this simulation is stepping in another thread");
        struct Idle {
            std::atomic<bool>& b;
            ~Idle() { b = false; }
        } idle{busy_};
        SignalPoll poll;
        long long done = 0;
        while (done < n) {
            {
                py::gil_scoped_release nogil;
                while (done < n) {
                    sim_->step();
                    ++done;
                    if (poll.due()) break;
                }
            }
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        }
    }

    /// Steps until `until` (s, from t = 0: the step count ceil(until/dt), as `rbcsph run`
    /// counts time.end); callback(sim) every `every` s (and at the end); a callback that returns
    /// False stops the run there.
    void run(py::object self, Real until, Real every, const py::object& callback) {
        const Real dt = sim_->dt();
        const auto end = static_cast<long long>(std::ceil(until / dt - 1e-6));
        const Real per = every > 0 ? every / dt : 0;
        long long mark = per > 0 ? static_cast<long long>(std::floor(static_cast<Real>(sim_->stepCount()) / per + 1e-9)) + 1
                                 : 0;
        while (sim_->stepCount() < end) {
            long long next = end;
            bool atMark = false;
            if (per > 0) {
                const long long k = std::max(sim_->stepCount() + 1, std::llround(per * static_cast<Real>(mark)));
                if (k <= next) { next = k; atMark = true; }
            }
            step(next - sim_->stepCount());
            if (atMark) ++mark;
            if (!callback.is_none() && (atMark || sim_->stepCount() == end)) {
                const py::object r = callback(self);
                if (py::isinstance<py::bool_>(r) && !r.cast<bool>()) return;
            }
        }
    }

    py::list cells() {
        py::list out;
        const auto& ps = sim_->particles();
        for (std::size_t k = 0; k < trackers_.size(); ++k) {
            const analysis::CellMetrics m = trackers_[k].measure(ps, sim_->params().box, sim_->indexOfId());
            py::dict d;
            d["centroid"] = py::make_tuple(m.centroid.x, m.centroid.y);
            d["velocity"] = py::make_tuple(m.velocity.x, m.velocity.y);
            d["area"] = m.area;
            d["perimeter"] = m.perimeter;
            d["length"] = m.length;
            d["width"] = m.width;
            d["inclination"] = m.inclination;
            d["tagged_material_angle"] = m.taggedMaterialAngle;
            d["tagged_polar_angle"] = m.taggedPolarAngle;
            d["deformation_index"] = m.deformationIndex;
            d["rear_depth"] = m.rearDepth;
            d["front_depth"] = m.frontDepth;
            d["symmetry_error"] = m.symmetryError;
            d["wrong_side"] = m.wrongSide;
            d["cytoplasm_rotation"] = m.cytoplasmRotation;
            d["membrane_rotation"] = m.membraneRotation;
            d["energies"] = energiesDict(membranes_->energies(k));
            const auto& ring = trackers_[k].ring();
            py::array_t<Real> r({static_cast<py::ssize_t>(ring.size()), py::ssize_t{2}});
            auto w = r.mutable_unchecked<2>();
            for (std::size_t i = 0; i < ring.size(); ++i) {
                w(static_cast<py::ssize_t>(i), 0) = ring[i].x;
                w(static_cast<py::ssize_t>(i), 1) = ring[i].y;
            }
            d["ring"] = r;
            d["first_id"] = scene_.cells[k].firstId;
            d["membrane_particles"] = scene_.cells[k].membraneCount;
            d["cytoplasm_particles"] = scene_.cells[k].cytoplasmCount;
            out.append(d);
        }
        return out;
    }

    fs::path writeFrame(const fs::path& dir) {
        auto& f = frames_[fs::absolute(dir).lexically_normal().string()];
        if (!f) {
            fs::create_directories(dir / "frames");
            f = std::make_unique<FrameDir>(dir);
        }
        char name[64];
        std::snprintf(name, sizeof name, "frames/frame_%06d.vtu", f->next++);
        io::writeVtu(dir / name, sim_->particles(), sim_->time());
        f->pvd.add(sim_->time(), name);
        return dir / name;
    }

    void checkpoint(const fs::path& file) const {
        io::Checkpoint c;
        scenario::saveSimulation(*sim_, c);
        c.text[kCaseKey] = caseText_;
        if (file.has_parent_path()) fs::create_directories(file.parent_path());
        io::writeCheckpoint(file, c);
    }

    static std::unique_ptr<PySimulation> resume(const fs::path& path) {
        const bool dir = fs::is_directory(path);
        const io::Checkpoint ck = dir ? scenario::loadRunCheckpoint(path) : io::readCheckpoint(path);
        const auto it = ck.text.find(kCaseKey);
        if (it != ck.text.end()) {
            auto s = std::make_unique<PySimulation>(scenario::Case::fromString(it->second, path.string() + " (its case)"),
                                                    &ck);
            s->caseText_ = it->second;  // as written, not re-resolved (its header names the first source)
            return s;
        }
        // A run directory's checkpoint (rbcsph run, run_case): the case is beside it.
        const fs::path cfg = (dir ? path : path.parent_path()) / "config.resolved.toml";
        if (!fs::exists(cfg))
            throw UserError(path.string() + ": the checkpoint holds no case and there is no config.resolved.toml beside it");
        return std::make_unique<PySimulation>(scenario::Case::fromFile(cfg), &ck);
    }

private:
    scenario::Scene scene_;
    std::string caseText_;
    coupling::MembraneForces* membranes_ = nullptr;  ///< owned by sim_; null without cells
    std::unique_ptr<sim::Simulation> sim_;
    std::vector<analysis::CellTracker> trackers_;
    std::map<std::string, std::unique_ptr<FrameDir>> frames_;
    std::atomic<bool> busy_{false};
};

/// sim.particles: the fields as numpy views, in the particles' current order (it changes when
/// the neighbour list is rebuilt: follow a particle by its id, index_of_id()).
struct ParticleViews {
    py::object owner;  ///< the Simulation
    PySimulation* s;
    ParticleSet& ps() const { return s->sim().particles(); }
};

void bindSimulation(py::module_& m) {
    py::class_<ParticleViews> pv(m, "Particles",
                                 "The particles of a Simulation as numpy views of its arrays (no copy), in the "
                                 "current order, which changes when the neighbour list is rebuilt (follow a particle "
                                 "by `id`, or index_of_id()). x, y, vx, vy, rho are writeable: a write is seen by the "
                                 "next step. The rest is read-only (materials and kinds are cached per list build).");
    auto field = [&](const char* name, auto member, bool writeable, const char* doc) {
        pv.def_property_readonly(
            name, [member, writeable](const ParticleViews& v) { return view(v.ps().*member, v.owner, writeable); },
            doc);
    };
    field("x", &ParticleSet::x, true, "position along x (m), wrapped into the periodic box");
    field("y", &ParticleSet::y, true, "position along y (m)");
    field("vx", &ParticleSet::vx, true, "velocity along x (m/s); walls: their prescribed velocity");
    field("vy", &ParticleSet::vy, true, "velocity along y (m/s)");
    field("rho", &ParticleSet::rho, true, "density (kg/m^3)");
    field("p", &ParticleSet::p, false, "pressure (Pa), from the EOS at the last step");
    field("ax", &ParticleSet::ax, false, "acceleration along x (m/s^2) of the last step");
    field("ay", &ParticleSet::ay, false, "acceleration along y (m/s^2) of the last step");
    field("mass", &ParticleSet::mass, false, "mass per unit depth (kg/m)");
    field("rho0", &ParticleSet::rho0, false, "reference density of the particle's material (kg/m^3)");
    field("mu", &ParticleSet::mu, false, "dynamic viscosity of the particle's material (Pa s)");
    field("phase", &ParticleSet::phase, false, "0 plasma, 1 cytoplasm, 2 membrane, 3 wall (int32)");
    field("cell", &ParticleSet::cell, false, "the cell of a cytoplasm or membrane particle, -1 otherwise (int32)");
    field("id", &ParticleSet::id, false, "stable id 0..N-1, kept through reordering (int64)");
    pv.def("__len__", [](const ParticleViews& v) { return v.ps().size(); });
    pv.def(
        "index_of_id",
        [](const ParticleViews& v) {
            const auto& idx = v.s->sim().indexOfId();
            return py::array_t<std::uint32_t>(static_cast<py::ssize_t>(idx.size()), idx.data());
        },
        "A copy of the map from stable id to current index (uint32): x[index_of_id()] is x in id order.");

    py::class_<PySimulation> sim(
        m, "Simulation",
        "A case built in this process (Case.build(), Simulation.resume()): step it, look at and change "
        "its particles, measure its cells, write frames and checkpoints.");
    sim.def("step", &PySimulation::step, py::arg("n") = 1,
            "Advance n time steps (the GIL is released; Ctrl-C raises KeyboardInterrupt between two steps, the "
            "state intact). Raises InstabilityError when a guard trips.");
    sim.def(
        "run",
        [](py::object self, Real until, std::optional<Real> every, py::object callback) {
            self.cast<PySimulation&>().run(self, until, every.value_or(0), callback);
        },
        py::arg("until"), py::arg("every") = py::none(), py::arg("callback") = py::none(),
        "Step until simulated time `until` (s, counted from t = 0 as time.end is), calling callback(sim) every "
        "`every` s and at the end; a callback that returns False stops there.");
    sim.def_property_readonly("time", [](PySimulation& s) { return s.sim().time(); }, "simulated time (s)");
    sim.def_property_readonly("dt", [](PySimulation& s) { return s.sim().dt(); }, "time step (s)");
    sim.def_property_readonly("step_count", [](PySimulation& s) { return s.sim().stepCount(); }, "steps so far");
    sim.def_property_readonly("neighbour_builds", [](PySimulation& s) { return s.sim().neighbourBuilds(); },
                              "neighbour-list builds so far (each one may reorder the particles)");
    sim.def_property_readonly(
        "particles", [](py::object self) { return ParticleViews{self, &self.cast<PySimulation&>()}; },
        "The particles as numpy views (Particles).");
    sim.def_property_readonly("cells", &PySimulation::cells,
                              "Each cell's metrics now (a list of dicts, as the columns of cell.csv: centroid, area, "
                              "length, width, inclination, deformation_index, ..., energies, the unwrapped ring). "
                              "The major axis keeps its sign between calls: call it often for unwrapped angles.");
    sim.def_property_readonly(
        "box",
        [](PySimulation& s) {
            const Box& b = s.sim().params().box;
            py::dict d;
            d["xlo"] = b.xlo;
            d["xhi"] = b.xhi;
            d["ylo"] = b.ylo;
            d["yhi"] = b.yhi;
            d["periodic"] = b.periodic;
            return d;
        },
        "The box (m): x periodic in [xlo, xhi) or closed, y in [ylo, yhi].");
    sim.def_property_readonly("kind", [](PySimulation& s) { return s.scene().spec.kind; }, "case.kind");
    sim.def_property_readonly("stable_time_step", [](PySimulation& s) { return s.scene().stableTimeStep(); },
                              "the smallest stability limit of the step (s)");
    sim.def("resolved_toml", &PySimulation::caseText, "The resolved case (every default filled in) as TOML text.");
    sim.def("resolved", [](PySimulation& s) { return tomlDict(s.caseText()); }, "The resolved case as a dict.");
    sim.def("describe", [](PySimulation& s) { return scenario::describeScene(s.scene()); },
            "The build's summary, as `rbcsph run` prints it.");
    sim.def(
        "timers",
        [](PySimulation& s) {
            py::dict d;
            for (const auto& [name, sec] : s.sim().timers().entries()) d[py::str(name)] = sec;
            return d;
        },
        "Seconds spent in each phase of the step so far.");
    sim.def("write_frame", &PySimulation::writeFrame, py::arg("dir"),
            "Write the current state as DIR/frames/frame_NNNNNN.vtu (numbered per DIR from 0) listed in DIR/run.pvd, "
            "as in a run directory. Returns the file's path.");
    sim.def("checkpoint", &PySimulation::checkpoint, py::arg("path"),
            "Write the whole state to a checkpoint file, with the resolved case in it: Simulation.resume(path) "
            "continues bit for bit.");
    sim.def_static("resume", &PySimulation::resume, py::arg("path"),
                   "A Simulation from a checkpoint: a file from checkpoint() (it holds its case), or a run "
                   "directory of `rbcsph run` / run_case (its checkpoint.bin and config.resolved.toml). Raises "
                   "InputError for an unreadable checkpoint.");

    py::class_<scenario::Case>(m, "Case",
                               "A case file read and validated: every key checked, nothing built or written yet.")
        .def_static(
            "from_file",
            [](const fs::path& path, const py::object& overrides) {
                return scenario::Case::fromFile(path, overrideStrings(overrides));
            },
            py::arg("path"), py::arg("overrides") = py::none(),
            "Read a case file with overrides ({\"section.key\": value} or [\"section.key=value\"], as --set).")
        .def_static(
            "from_string",
            [](const std::string& text, const py::object& overrides, const std::string& name) {
                return scenario::Case::fromString(text, name, overrideStrings(overrides));
            },
            py::arg("text"), py::arg("overrides") = py::none(), py::arg("name") = "<string>",
            "Read a case from TOML text; `name` names it in messages.")
        .def_property_readonly("kind", [](const scenario::Case& c) { return c.spec().kind; }, "case.kind")
        .def_property_readonly("description", [](const scenario::Case& c) { return c.spec().description; })
        .def("resolved", [](const scenario::Case& c) { return tomlDict(c.config().resolvedToml()); },
             "Every key with the value used (defaults filled in), as a dict.")
        .def("resolved_toml", [](const scenario::Case& c) { return c.config().resolvedToml(); },
             "The same as TOML text (config.resolved.toml).")
        .def(
            "build",
            [](const scenario::Case& c, int threads) {
                if (threads < 0) throw UserError("build: threads = " + std::to_string(threads) + " (expected >= 0)");
                if (threads > 0) omp_set_num_threads(threads);
                simd::chosenTarget();
                py::gil_scoped_release nogil;  // the membrane's rest shape is computed here
                return std::make_unique<PySimulation>(c, nullptr);
            },
            py::arg("threads") = 0,
            "Build the scene (as `rbcsph run` builds it) and initialise it: a Simulation at t = 0. threads: OpenMP "
            "threads (0: leave as is).");
}

}  // namespace rbcsph::python
