/// \file The module `rbcsph`: the error channels as Python exceptions, run_case (what
/// `rbcsph run` does, through the same scenario::runOptions and scenario::runCase), and Case.
#include <omp.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>

#include "core/build_info.hpp"
#include "core/error.hpp"
#include "bindings.hpp"
#include "scenario/case.hpp"
#include "scenario/run_output.hpp"
#include "simd/target.hpp"

namespace rbcsph::python {

namespace {

/// The program prints every message on one line (app/main.cpp); so does the module.
std::string oneLine(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

/// A TOML value for an override (Config::applyOverride parses it as TOML).
std::string tomlValue(const py::handle& v) {
    if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
    // Python's repr is the shortest round-trip form, and TOML reads it (1e-05, inf, nan).
    if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) return py::repr(v).cast<std::string>();
    if (py::isinstance<py::str>(v)) {
        std::string s = v.cast<std::string>(), q = "\"";
        for (char c : s) {
            if (c == '"' || c == '\\') q += '\\';
            q += c;
        }
        return q + "\"";
    }
    // Lists and the like: as Python writes them, which TOML reads for numbers and strings.
    return py::str(v).cast<std::string>();
}

PyObject* gInstabilityError = nullptr;

py::object summaryOf(const std::filesystem::path& dir) {
    const auto file = dir / "summary.json";
    if (!std::filesystem::exists(file)) return py::none();
    py::object json = py::module_::import("json");
    py::object io = py::module_::import("io");
    py::object f = io.attr("open")(file.string(), "r");
    py::object d = json.attr("load")(f);
    f.attr("close")();
    return d;
}

}  // namespace

std::vector<std::string> overrideStrings(const py::object& overrides) {
    std::vector<std::string> out;
    if (overrides.is_none()) return out;
    if (py::isinstance<py::dict>(overrides)) {
        for (auto [k, v] : overrides.cast<py::dict>())
            out.push_back(py::str(k).cast<std::string>() + "=" + tomlValue(v));
        return out;
    }
    if (py::isinstance<py::str>(overrides))
        throw py::type_error("overrides: a dict {\"section.key\": value} or a list of \"section.key=value\"");
    for (auto item : overrides) out.push_back(py::str(item).cast<std::string>());
    return out;
}

}  // namespace rbcsph::python

PYBIND11_MODULE(rbcsph, m) {
    using namespace rbcsph;
    using namespace rbcsph::python;
    namespace fs = std::filesystem;
    m.doc() =
        "rbcsph: red blood cells deforming in microvessels, 2D SPH + spring-network membrane.\n"
        "The same library as the `rbcsph` program: run_case() is `rbcsph run`; Case and Simulation\n"
        "build and step a case in this process, with the particles as numpy views; rbcsph.membrane\n"
        "is the ring model alone. SI units throughout (docs/units.md). See docs/python.md.";
    m.attr("__version__") = build::kVersion;
    m.attr("git_commit") = build::kGitCommit;

    // Errors: bad input is a ValueError, an unstable run carries what tripped.
    static py::exception<UserError> inputError(m, "InputError", PyExc_ValueError);
    inputError.attr("__doc__") =
        "Bad input (a case file, key, value, override or path): the program's exit-code-2 error, "
        "with the same one-line message.";
    static py::exception<InstabilityError> instability(m, "InstabilityError", PyExc_RuntimeError);
    instability.attr("__doc__") =
        "The run left its validity domain (a guard tripped): the program's exit-code-3 error, with the "
        "same one-line message. Attributes: check (str: the guard), step (int), particle (int: the stable "
        "id named in the message, or None).";
    instability.attr("check") = py::none();
    instability.attr("step") = py::none();
    instability.attr("particle") = py::none();
    gInstabilityError = instability.ptr();
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const UserError& e) {
            PyErr_SetString(inputError.ptr(), oneLine(e.what()).c_str());
        } catch (const InstabilityError& e) {
            py::object type = py::reinterpret_borrow<py::object>(gInstabilityError);
            py::object ex = type(oneLine(e.what()));
            ex.attr("check") = e.check().empty() ? py::object(py::none()) : py::object(py::str(e.check()));
            ex.attr("step") = e.step() >= 0 ? py::object(py::int_(e.step())) : py::object(py::none());
            ex.attr("particle") = e.particle() >= 0 ? py::object(py::int_(e.particle())) : py::object(py::none());
            PyErr_SetObject(gInstabilityError, ex.ptr());
        } catch (const Interrupted& e) {
            PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
        }
    });

    m.def(
        "set_threads", [](int n) {
            if (n < 1) throw UserError("set_threads: " + std::to_string(n) + " threads (expected >= 1)");
            omp_set_num_threads(n);
        },
        py::arg("n"), "OpenMP threads for the following steps and runs (process-wide, as --threads).");
    m.def("threads", [] { return omp_get_max_threads(); }, "OpenMP threads the next step will use.");
    m.def("simd_target", [] { return std::string(simd::targetName(simd::chosenTarget())); },
          "The SIMD target the vector kernels run on (RBCSPH_SIMD chooses another).");

    m.def(
        "run_case",
        [](std::optional<fs::path> path, const fs::path& out, const py::object& overrides, int threads, bool overwrite,
           bool plots, bool resume) {
            if (threads < 0) throw UserError("run_case: threads = " + std::to_string(threads) + " (expected >= 0)");
            if (!resume && !path) throw UserError("run_case: a case file is required (or resume=True)");
            if (resume && path) throw UserError("run_case: resume=True continues the run in `out`; give no case file");
            simd::chosenTarget();  // a bad RBCSPH_SIMD is bad input, as in the program
            scenario::RunOptions o = scenario::runOptions(path ? path->string() : std::string(), out.string(), resume,
                                                          overrideStrings(overrides), overwrite, threads, plots,
                                                          RBCSPH_SCRIPTS_DIR);
            // Python keeps its own signal handlers; Ctrl-C is read from them between steps.
            o.handleSignals = false;
            SignalPoll poll;
            std::optional<py::error_already_set> pending;
            o.stopRequested = [&] {
                if (!poll.due()) return false;
                py::gil_scoped_acquire gil;
                if (PyErr_CheckSignals() == 0) return false;
                pending.emplace();  // the exception the handler raised (KeyboardInterrupt)
                return true;
            };
            try {
                py::gil_scoped_release nogil;
                scenario::runCase(o);
            } catch (const Interrupted& e) {
                if (pending && !pending->matches(PyExc_KeyboardInterrupt)) throw py::error_already_set(*pending);
                pending.reset();
                const std::string msg = std::string(e.what()) + " (from Python: rbcsph.run_case(out=" +
                                        py::repr(py::str(out.string())).cast<std::string>() + ", resume=True))";
                PyErr_SetString(PyExc_KeyboardInterrupt, msg.c_str());
                throw py::error_already_set();
            }
            return summaryOf(out);
        },
        py::arg("path") = py::none(), py::arg("out"), py::arg("overrides") = py::none(), py::arg("threads") = 0,
        py::arg("overwrite") = false, py::arg("plots") = true, py::arg("resume") = false,
        "Run a case exactly as `rbcsph run PATH --out OUT [--set k=v ...] [--overwrite] [--threads N]` "
        "(resume=True: `rbcsph run --resume OUT`): the same run directory, byte for byte apart from "
        "timings. overrides: {\"time.end\": 1e-3} or [\"time.end=1e-3\"]. threads: OpenMP threads (0: "
        "leave as is). Returns summary.json as a dict. Raises InputError, InstabilityError; Ctrl-C "
        "writes a checkpoint and raises KeyboardInterrupt (resume with resume=True).");

    bindSimulation(m);
    bindMembrane(m);
}
