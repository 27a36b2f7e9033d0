#pragma once
/// \file The fixed problems of the benchmarks (`rbcsph bench`, bench/*.cpp), built here so that
/// the app and the benchmark programs hold no physics of their own.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "scenario/channel.hpp"
#include "sim/simulation.hpp"

namespace rbcsph::scenario {

/// The LAMMPS in.poiseuille problem (shared/bench/lammps): nx x ny plasma particles at
/// dx = 0.2 um between 3 wall rows per side, h = 1.5 dx (Lucy support 3 dx), Tait EOS,
/// c = 10 m/s, mu = 1.2e-3 Pa s, dt = 1 ns, body force for u_max = 1 mm/s, started from the
/// steady parabola.
BuiltChannel buildLammpsPoiseuille(int nx, int ny);

/// A case file built as `rbcsph run` builds it, force terms included (not initialised).
std::unique_ptr<sim::Simulation> makeCellSimulation(const std::filesystem::path& caseFile,
                                                    const std::vector<std::string>& overrides = {});

/// The vessel problems of `rbcsph bench` (docs/geometry.md, "Speed"), or null for another name:
///   stenosis: cases/stenosis.toml (the cell carried through the stenosis);
///   stenosis-flat: the same case with wall[0].severity = 0, the flat channel of the same width,
///     length and resolution.
std::unique_ptr<sim::Simulation> makeVesselProblem(const std::string& name, const std::filesystem::path& casesDir);

}  // namespace rbcsph::scenario
