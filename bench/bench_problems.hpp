#pragma once
/// \file Fixed problems for the kernel benchmarks (the same as `rbcsph bench`, src/app/cmd_bench.cpp).
#include <memory>
#include <string>

#include "scenario/benchmark_problems.hpp"

namespace rbcsph::bench {

/// The LAMMPS in.poiseuille problem (scenario::buildLammpsPoiseuille).
inline scenario::BuiltChannel lammpsPoiseuille(int nx, int ny) { return scenario::buildLammpsPoiseuille(nx, ny); }

/// nx x ny of the 5k ... 320k problems (nx (ny + 6) = 5300, 20600, 81200, 322400 particles).
inline std::pair<int, int> lammpsSize(long n) {
    if (n <= 5300) return {50, 100};
    if (n <= 20600) return {100, 200};
    if (n <= 81200) return {200, 400};
    return {400, 800};
}

/// cases/shear.toml as `rbcsph run` builds it, membrane force included.
inline std::unique_ptr<sim::Simulation> shearCase() {
    return scenario::makeCellSimulation(std::string(RBCSPH_SOURCE_DIR) + "/cases/shear.toml");
}

}  // namespace rbcsph::bench
