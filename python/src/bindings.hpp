#pragma once
/// \file The Python module's pieces (ARCHITECTURE.md: bindings are a thin layer over the same
/// libraries as the program; nothing in the libraries knows Python). Each file binds one part:
/// module.cpp (errors, run_case, Case), simulation.cpp (Simulation and its numpy views),
/// membrane.cpp (the ring model alone).
#include <pybind11/pybind11.h>

#include <chrono>
#include <string>
#include <vector>

namespace rbcsph::python {

namespace py = pybind11;

void bindSimulation(py::module_& m);
void bindMembrane(py::module_& m);

/// "section.key=value" strings from a dict {"section.key": value} (values as TOML: numbers
/// in round-trip form, bools, strings quoted) or a list of such strings.
std::vector<std::string> overrideStrings(const py::object& overrides);

/// Looks at Python's pending signals at most every `kSignalPoll` while C++ runs with the GIL
/// released: Ctrl-C is noticed within a few milliseconds, at no measurable cost per step.
class SignalPoll {
public:
    static constexpr std::chrono::milliseconds kSignalPoll{5};
    /// Time to look (the GIL is not needed for this).
    bool due() {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_ < kSignalPoll) return false;
        last_ = now;
        return true;
    }

private:
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace rbcsph::python
