/// \file `rbcsph bench`: whole time steps on fixed problems (STYLE habit 11: benchmarks are
/// programs). Problems:
///   lammps-5k, lammps-20k, lammps-80k, lammps-320k: the LAMMPS baseline problem
///     (../shared/bench/lammps/in.poiseuille) reproduced exactly: nx x ny plasma particles at
///     dx = 0.2 um between 3 wall rows per side, h = 1.5 dx (support 3 dx, as the Lucy hfac = 3),
///     Tait EOS, c = 10 m/s, mu = 1.2e-3 Pa s, rho0 = 1025 kg/m^3, dt = 1 ns, body force for
///     u_max = 1 mm/s, started from the steady parabola (LAMMPS init = parabola);
///   shear, poiseuille-cell: cases/shear.toml and cases/poiseuille.toml built as `rbcsph run`
///     builds them (membrane force included), without output.
/// Each measurement: build, initialise, warm-up, then `repeats` timed runs of a fixed number
/// of steps; the median is reported with min and max, with the Simulation's phase timers.
#include <omp.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/config.hpp"
#include "io/json_writer.hpp"
#include "io/run_dir.hpp"
#include "scenario/benchmark_problems.hpp"
#include "sim/simulation.hpp"
#include "simd/target.hpp"

namespace rbcsph::app {

namespace {

struct BenchArgs {
    std::vector<std::string> problems{"lammps-5k", "lammps-20k", "lammps-80k", "lammps-320k", "shear"};
    std::vector<int> threads{1, 2};
    int repeats = 5;
    double seconds = 2.0;    ///< target wall time of one timed run
    long long steps = 0;     ///< fixed steps per run (0: from `seconds`)
    std::string json;
    std::string casesDir = std::string(RBCSPH_SCRIPTS_DIR) + "/../cases";
    std::string dump;        ///< write the final state (sorted by id) of the last run here
};

sim::Simulation lammpsPoiseuille(int nx, int ny) {
    scenario::BuiltChannel b = scenario::buildLammpsPoiseuille(nx, ny);
    return sim::Simulation(b.params, std::move(b.particles));
}

sim::Simulation makeProblem(const std::string& name, const std::string& casesDir) {
    if (name == "lammps-5k") return lammpsPoiseuille(50, 100);
    if (name == "lammps-20k") return lammpsPoiseuille(100, 200);
    if (name == "lammps-80k") return lammpsPoiseuille(200, 400);
    if (name == "lammps-320k") return lammpsPoiseuille(400, 800);
    if (name == "shear") return std::move(*scenario::makeCellSimulation(casesDir + "/shear.toml"));
    if (name == "poiseuille-cell") return std::move(*scenario::makeCellSimulation(casesDir + "/poiseuille.toml"));
    if (auto vessel = scenario::makeVesselProblem(name, casesDir)) return std::move(*vessel);  // stenosis, stenosis-flat
    throw UserError("bench: unknown problem '" + name +
                    "' (valid: lammps-5k, lammps-20k, lammps-80k, lammps-320k, shear, poiseuille-cell)");
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

long long peakRssKiB() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}

void dumpState(const sim::Simulation& s, const std::string& file) {
    const ParticleSet& ps = s.particles();
    std::ofstream out(file);
    if (!out) throw UserError(file + ": cannot write --dump file");
    out.precision(17);
    out << "id,x,y,vx,vy,rho,p\n";
    for (std::size_t k = 0; k < ps.size(); ++k) {
        const std::size_t i = s.indexOfId()[k];
        out << ps.id[i] << ',' << ps.x[i] << ',' << ps.y[i] << ',' << ps.vx[i] << ',' << ps.vy[i] << ','
            << ps.rho[i] << ',' << ps.p[i] << '\n';
    }
}

io::Json measure(const std::string& problem, int threads, const BenchArgs& a) {
    omp_set_num_threads(threads);
    sim::Simulation s = makeProblem(problem, a.casesDir);
    s.initialise();
    const double n = static_cast<double>(s.particles().size());
    // Warm-up: at least 0.3 s and 20 steps (exactly 20 with --steps, so that the final state
    // is reproducible for --dump); it also calibrates the steps of a timed run.
    using clock = std::chrono::steady_clock;
    const auto w0 = clock::now();
    long long warm = 0;
    while (warm < 20 || (a.steps == 0 && std::chrono::duration<double>(clock::now() - w0).count() < 0.3)) {
        s.step();
        ++warm;
    }
    const double perStep = std::chrono::duration<double>(clock::now() - w0).count() / static_cast<double>(warm);
    const long long steps = a.steps > 0 ? a.steps : std::max(10LL, static_cast<long long>(a.seconds / perStep));

    std::vector<double> rates;
    std::vector<std::vector<double>> phaseRates;  // per repeat: seconds per phase
    std::vector<std::string> phaseNames;
    for (int r = 0; r < a.repeats; ++r) {
        s.timers().reset();
        const auto t0 = clock::now();
        for (long long k = 0; k < steps; ++k) s.step();
        const double wall = std::chrono::duration<double>(clock::now() - t0).count();
        rates.push_back(n * static_cast<double>(steps) / wall);
        std::vector<double> ph;
        phaseNames.clear();
        for (const auto& [name, sec] : s.timers().entries()) {
            phaseNames.push_back(name);
            ph.push_back(sec);
        }
        phaseRates.push_back(ph);
    }
    // The phase breakdown of the median run.
    std::vector<std::size_t> idx(rates.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) { return rates[i] < rates[j]; });
    const std::size_t med = idx[idx.size() / 2];

    io::Json j;
    j.set("problem", problem);
    j.set("particles", static_cast<long long>(n));
    j.set("threads", threads);
    j.set("dt", s.dt());
    j.set("steps_per_run", steps);
    j.set("repeats", a.repeats);
    j.set("warmup_steps", warm);
    j.set("neighbour_builds", s.neighbourBuilds());
    j.set("candidates_per_particle", static_cast<double>(s.neighbours().candidateCount()) / n);
    j.set("half_list_batches_per_particle", static_cast<double>(s.neighbours().batchTotal()) / n);
    j.set("half_list_lanes_per_particle", static_cast<double>(s.neighbours().batchLanesUsed()) / n);
    j.set("particle_steps_per_second", median(rates));
    j.set("particle_steps_per_second_min", *std::min_element(rates.begin(), rates.end()));
    j.set("particle_steps_per_second_max", *std::max_element(rates.begin(), rates.end()));
    j.set("all_runs", rates);
    const double medWall = n * static_cast<double>(steps) / rates[med];
    io::Json phases;
    std::string line;
    for (std::size_t k = 0; k < phaseNames.size(); ++k) {
        const double sec = phaseRates[med][k];
        io::Json p;
        p.set("seconds_per_step", sec / static_cast<double>(steps));
        p.set("fraction", sec / medWall);
        phases.set(phaseNames[k], p);
        char buf[64];
        std::snprintf(buf, sizeof buf, " %s %.0f%%", phaseNames[k].c_str(), 100.0 * sec / medWall);
        line += buf;
    }
    j.set("phases", phases);
    j.set("peak_rss_kib", peakRssKiB());
    j.set("peak_rss_bytes_per_particle", static_cast<double>(peakRssKiB()) * 1024.0 / n);
    j.set("simd_target", simd::targetName(s.params().simdTarget));
    std::fprintf(stderr, "%-16s N=%8.0f threads=%d simd=%s steps=%lld builds=%lld batches=%.2f: %7.3f M particle-steps/s [%.3f-%.3f];%s\n",
                 problem.c_str(), n, threads, simd::targetName(s.params().simdTarget).c_str(), steps, s.neighbourBuilds(),
                 static_cast<double>(s.neighbours().batchTotal()) / n, median(rates) / 1e6,
                 *std::min_element(rates.begin(), rates.end()) / 1e6,
                 *std::max_element(rates.begin(), rates.end()) / 1e6, line.c_str());
    if (!a.dump.empty()) dumpState(s, a.dump);
    return j;
}

}  // namespace

void addBenchCommand(CLI::App& app, Action& action) {
    auto a = std::make_shared<BenchArgs>();
    auto* cmd = app.add_subcommand("bench", "Benchmark whole time steps on fixed problems (docs/performance.md)");
    cmd->add_option("--problems,-p", a->problems,
                    "Problems: lammps-5k lammps-20k lammps-80k lammps-320k shear poiseuille-cell")
        ->delimiter(',');
    cmd->add_option("--threads,-j", a->threads, "Thread counts to measure (e.g. 1,2)")->delimiter(',');
    cmd->add_option("--repeats,-r", a->repeats, "Timed runs per measurement (median reported)")
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--seconds", a->seconds, "Target wall time of one timed run (s)")->check(CLI::Range(0.01, 3600.0));
    cmd->add_option("--steps", a->steps, "Fixed steps per timed run (overrides --seconds)")
        ->check(CLI::Range(1LL, 1000000000LL));
    cmd->add_option("--json", a->json, "Write the results as JSON to this file");
    cmd->add_option("--cases", a->casesDir, "Directory holding shear.toml and poiseuille.toml");
    cmd->add_option("--dump", a->dump, "Write the final state (CSV sorted by id, %.17g) of the last measurement");
    cmd->callback([a, &action] {
        action = [a] {
            io::Json results = io::buildInfoJson(omp_get_max_threads(), "rbcsph bench");
            int k = 0;
            io::Json all;
            for (const auto& p : a->problems)
                for (int t : a->threads) all.set(std::to_string(k++), measure(p, t, *a));
            results.set("measurements", all);
            if (!a->json.empty()) results.write(a->json);
            return 0;
        };
    });
}

}  // namespace rbcsph::app
