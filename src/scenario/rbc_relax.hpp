#pragma once
/// \file The `relax` case: the membrane's rest shape (paper section 2.1, Figures 1-3).
///
/// readRelaxCase() reads and validates every key of the case (so that bad input fails before
/// anything is written); runRelaxCase() computes the shape, checks it is a minimum and writes
/// the run directory. Keys and outputs are documented in docs/membrane.md.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core/types.hpp"
#include "io/config.hpp"
#include "membrane/membrane_params.hpp"

namespace rbcsph::scenario {

/// The validated case. Units as in the TOML keys (SI).
struct RelaxCase {
    // [membrane]
    int particles = membrane::kPaperParticles;        ///< N (1)
    Real radius = membrane::kPaperRadius;             ///< R0 of the initial circle (m)
    Real areaFraction = membrane::kPaperAreaFraction; ///< se / (pi R0^2) (1)
    std::string preset = "section-2.1";
    membrane::Stiffness stiffness;  ///< for the paper's ring, after kl/kb/ks overrides (J/m)
    membrane::MembraneParams params;  ///< rescaled to this ring (makeParams)
    // [relax]
    std::string method = "minimise";  ///< "minimise" | "dynamics"
    Real forceTolerance = 1e-6;       ///< on max |F_i| / (Kb/l0) (1)
    Real perturbation = 0.01;         ///< symmetry-breaking amplitude (1)
    int perturbationMode = 2;         ///< its azimuthal mode number (1)
    Real minimumCheckAmplitude = 0.05;  ///< random displacement / l0 for the minimum check (1)
    std::uint64_t seed = 1;           ///< of the minimum check's random displacement
    Real viscosity = 1e-3;            ///< mu of the surrounding fluid (Pa s), dynamics
    int frictionMode = 2;             ///< q = mode / R0 in zeta = 4 mu q l0, dynamics
    Real timeEnd = 0;                 ///< s, dynamics (resolved from "auto")
    Real maxStep = 0;                 ///< s, dynamics (resolved from "auto")
    Real stepGrowth = 1.05;           ///< per-step growth of dt, dynamics (1)
    // [output]
    bool plots = true;
};

/// Read and validate every key (UserError naming the key for anything out of range), then call
/// cfg.finish() so that an unknown key is an error too. Nothing is written.
RelaxCase readRelaxCase(io::Config& cfg);

/// Where and how to write.
struct RelaxRunOptions {
    std::filesystem::path outDir;
    bool overwrite = false;
    std::string commandLine;          ///< for run.json
    std::filesystem::path scriptsDir; ///< folder of plot_relax.py; empty = no figures
    std::string python = "/usr/bin/python3";
};

/// Relax, check, write config.resolved.toml, run.json, shape.csv, energy.csv, summary.json,
/// shape.vtp and the figures. Returns the exit code (0). Throws InstabilityError (exit 3) after
/// writing everything if the relaxation missed its force tolerance.
int runRelaxCase(const RelaxCase& c, const io::Config& cfg, const RelaxRunOptions& options);

}  // namespace rbcsph::scenario
