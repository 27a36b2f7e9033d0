// Many cells (issue 13): a [[cell]] table that places the one cell of a [membrane] case where
// [membrane] would is that case bit for bit; two cells in shear run bit-identically on one and
// two threads, and killed and resumed equal the uninterrupted run (the observers' per-cell
// state is in the checkpoint). Runs the library, then the real rbcsph binary.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "analysis/cell_metrics.hpp"
#include "scenario/case.hpp"
#include "scenario/scene.hpp"
#include "sim/simulation.hpp"
#include "support/run_binary.hpp"

using namespace rbcsph;
namespace fs = std::filesystem;

namespace {

using test::kBin;
using test::run;
using test::slurp;
using test::spawn;
using test::waitFor;
const std::string kCases = std::string(RBCSPH_SOURCE_DIR) + "/cases/";

fs::path scratch(const std::string& name) { return test::scratch("rbcsph_cells", name); }

std::vector<std::string> with(std::vector<std::string> head, const std::vector<std::string>& tail) {
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
}

/// The outputs that must not depend on threads or interruption (summary.json up to "timing").
void expectSameOutputs(const fs::path& a, const fs::path& b) {
    for (const char* f : {"series.csv", "cell.csv", "membrane.csv", "run.pvd", "suspension.csv", "suspension_profile.csv"}) {
        if (!fs::exists(a / f)) continue;
        EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs between " << a << " and " << b;
    }
    auto headline = [](const fs::path& p) {
        const std::string t = slurp(p);
        return t.substr(0, t.find("\"timing\""));
    };
    EXPECT_EQ(headline(a / "summary.json"), headline(b / "summary.json"));
    EXPECT_NE(headline(a / "summary.json").find("\"status\": \"ok\""), std::string::npos);
    int frames = 0;
    for (const auto& e : fs::directory_iterator(a / "frames")) {
        ++frames;
        EXPECT_EQ(slurp(e.path()), slurp(b / "frames" / e.path().filename())) << e.path().filename();
    }
    EXPECT_GT(frames, 2);
}

/// The state after `steps` steps, in id order.
std::vector<Real> stateAfter(const scenario::CaseSpec& spec, int steps) {
    auto scene = scenario::buildScene(spec);
    auto sim = scenario::makeSimulation(scene, std::move(scene.particles));
    sim->initialise();
    for (int k = 0; k < steps; ++k) sim->step();
    const auto& ps = sim->particles();
    std::vector<Real> out;
    for (std::size_t id = 0; id < ps.size(); ++id) {
        const std::uint32_t i = sim->indexOfId()[id];
        for (Real v : {ps.x[i], ps.y[i], ps.vx[i], ps.vy[i], ps.rho[i], ps.ax[i], ps.ay[i], ps.mass[i], ps.mu[i]})
            out.push_back(v);
        out.push_back(static_cast<Real>(ps.phase[i]));
        out.push_back(static_cast<Real>(ps.cell[i]));
    }
    return out;
}

// Two cells in shear, short: 2.4e-6 s (~280 steps), frames every 6e-7 s, checkpoints every 6e-7 s.
const std::vector<std::string> kShortPair{"--set", "time.end=2.4e-6", "--set", "output.interval=6e-7", "--set",
                                          "output.cell_interval=3e-7", "--set", "output.checkpoint_interval=6e-7",
                                          "--no-plots"};

}  // namespace

TEST(ManyCells, OneCellTableEqualsTheMembraneOnlyCaseBitForBit) {
    // cases/shear.toml places its cell by [membrane] (centre: the channel's middle, 6 and 3.5
    // um; orientation "along": angle 0). The same cell as a [[cell]] table: 300 steps (~18 of
    // them shift the fluid), every field of every particle equal (0 ulp).
    const std::string text = slurp(kCases + "shear.toml");
    std::string cellText = text;
    const auto at = cellText.find("orientation = \"along\"");
    ASSERT_NE(at, std::string::npos);
    cellText.erase(at, cellText.find('\n', at) - at);
    cellText += "\n[[cell]]\ncentre = [6.0e-6, 3.5e-6]\nangle = 0.0\n";
    const auto one = scenario::Case::fromString(text, "shear.toml").spec();
    const auto table = scenario::Case::fromString(cellText, "shear_cell_table.toml").spec();
    ASSERT_EQ(table.cells->cells.size(), 1u);
    EXPECT_EQ(table.cells->cells[0].key, "cell[0]");
    const auto a = stateAfter(one, 300), b = stateAfter(table, 300);
    ASSERT_EQ(a.size(), b.size());
    std::size_t differ = 0;
    for (std::size_t k = 0; k < a.size(); ++k) differ += a[k] != b[k];
    EXPECT_EQ(differ, 0u);
}

TEST(ManyCells, StiffnessScaleMultipliesTheThreeConstantsAndKeepsTheRestShape) {
    const std::string text = slurp(kCases + "two_cells_shear.toml");
    std::string stiff = text;
    const auto at = stiff.find("angle = 0.0\n\n[[cell]]");
    ASSERT_NE(at, std::string::npos);
    stiff.insert(at + 12, "stiffness_scale = 10.0\n");
    const auto spec = scenario::Case::fromString(stiff, "two_cells_stiff.toml").spec();
    const auto& c = spec.cells->cells;
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c[0].stiffnessScale, 10.0);
    EXPECT_EQ(c[0].params.kl, 10.0 * c[1].params.kl);
    EXPECT_EQ(c[0].params.kb, 10.0 * c[1].params.kb);
    EXPECT_EQ(c[0].params.ks, 10.0 * c[1].params.ks);
    EXPECT_EQ(c[0].params.l0, c[1].params.l0);
    const auto scene = scenario::buildScene(spec);
    ASSERT_EQ(scene.cells.size(), 2u);
    // One rest shape for both (scaling every constant keeps the minimum): equal areas, and the
    // stiff cell's membrane step sqrt(10) smaller (omega^2 is linear in the constants).
    // (the same ring rotated and moved: areas equal to round-off, 1e-12).
    EXPECT_NEAR(scene.cells[0].membraneArea / scene.cells[1].membraneArea, 1.0, 1e-12);
    EXPECT_NEAR(scene.cells[1].membraneTimeStep / scene.cells[0].membraneTimeStep, std::sqrt(10.0), 1e-12);
    // The second cell's membrane follows the first's in ids, and particles know their cell.
    EXPECT_EQ(scene.cells[1].firstId, static_cast<std::int64_t>(scene.cells[0].membraneCount));
    std::size_t own[2] = {0, 0};
    for (std::size_t i = 0; i < scene.particles.size(); ++i)
        if (scene.particles.cell[i] >= 0) ++own[scene.particles.cell[i]];
    EXPECT_EQ(own[0], scene.cells[0].membraneCount + scene.cells[0].cytoplasmCount);
    EXPECT_EQ(own[1], scene.cells[1].membraneCount + scene.cells[1].cytoplasmCount);
}

TEST(ManyCells, TwoCellsOnOneAndTwoThreadsAreBitIdentical) {
    // 6,000 fluid particles: the loops run in parallel. The contact term sums in id order on
    // one thread; the bound is 0 ulp.
    const fs::path one = scratch("t1"), two = scratch("t2");
    ASSERT_EQ(run(with({"run", kCases + "two_cells_shear.toml", "--out", one.string(), "--threads", "1"}, kShortPair),
                  one.string() + ".log"),
              0)
        << slurp(one.string() + ".log");
    ASSERT_EQ(run(with({"run", kCases + "two_cells_shear.toml", "--out", two.string(), "--threads", "2"}, kShortPair),
                  two.string() + ".log"),
              0);
    expectSameOutputs(one, two);
    // One row per cell per sample, the cell column second.
    const std::string csv = slurp(one / "cell.csv");
    EXPECT_NE(csv.find("time [s],cell [1],"), std::string::npos) << csv.substr(0, 200);
    EXPECT_NE(slurp(one / "summary.json").find("\"cell_count\": 2"), std::string::npos);
}

TEST(ManyCells, TwoCellsKilledAndResumedEqualTheUninterruptedRun) {
    const fs::path ref = scratch("ref"), kil = scratch("kil");
    const auto args = with(kShortPair, {"--threads", "1"});
    ASSERT_EQ(run(with({"run", kCases + "two_cells_shear.toml", "--out", ref.string()}, args), ref.string() + ".log"), 0);
    const pid_t pid = spawn(with({"run", kCases + "two_cells_shear.toml", "--out", kil.string()}, args), kil.string() + ".log");
    while (!fs::exists(kil / "checkpoint.bin")) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ::kill(pid, SIGKILL);
    const int rc = waitFor(pid);
    if (rc == 0) GTEST_SKIP() << "the run finished before the signal arrived";
    EXPECT_EQ(run({"run", "--resume", kil.string(), "--no-plots", "--threads", "1"}, kil.string() + ".r.log"), 0)
        << slurp(kil.string() + ".r.log");
    expectSameOutputs(ref, kil);
}

TEST(ManyCells, ASuspensionExtendedEqualsTheLongerRun) {
    // cases/suspension.toml (15 cells, 20,546 particles): run to 1.2 us, then resumed to
    // 2.4 us, against a run to 2.4 us; suspension.csv and its profile, cell.csv, summary.json
    // (the suspension's rows are in the checkpoint) byte for byte.
    const std::vector<std::string> common{"--set", "output.interval=6e-7", "--set", "output.cell_interval=3e-7",
                                          "--set", "output.checkpoint_interval=6e-7", "--no-plots", "--threads", "1"};
    const fs::path longer = scratch("susp_long"), extended = scratch("susp_ext");
    ASSERT_EQ(run(with({"run", kCases + "suspension.toml", "--out", longer.string(), "--set", "time.end=2.4e-6"}, common),
                  longer.string() + ".log"),
              0)
        << slurp(longer.string() + ".log");
    ASSERT_EQ(run(with({"run", kCases + "suspension.toml", "--out", extended.string(), "--set", "time.end=1.2e-6"}, common),
                  extended.string() + ".log"),
              0);
    ASSERT_EQ(run({"run", "--resume", extended.string(), "--set", "time.end=2.4e-6", "--no-plots", "--threads", "1"},
                  extended.string() + ".r.log"),
              0)
        << slurp(extended.string() + ".r.log");
    EXPECT_TRUE(fs::exists(longer / "suspension.csv"));
    EXPECT_TRUE(fs::exists(longer / "suspension_profile.csv"));
    expectSameOutputs(longer, extended);
}

TEST(ManyCells, APopulationIsReproducibleForASeedAndPlacedWithoutOverlap) {
    // cases/suspension.toml: Ht 0.25 of a 40 x 20 um channel (800 um^2) in cells of 13.55 um^2
    // enclose: round(14.76) = 15 cells, Ht 15 x 13.55 / 800 = 0.254 reached.
    const auto spec = [](const std::string& seed) {
        return scenario::Case::fromFile(kCases + "suspension.toml",
                                        {"cells.seed=" + seed, "cells.stiff_fraction=0.2"}).spec();
    };
    const auto a = scenario::buildScene(spec("13")), b = scenario::buildScene(spec("13")), c = scenario::buildScene(spec("14"));
    ASSERT_EQ(a.cells.size(), 15u);
    EXPECT_NEAR(a.hematocrit, 0.254, 0.001);
    const auto& ca = a.spec.cells->cells;
    const auto& cb = b.spec.cells->cells;
    const auto& cc = c.spec.cells->cells;
    bool seedMatters = false;
    int stiff = 0;
    for (std::size_t k = 0; k < ca.size(); ++k) {
        EXPECT_EQ(ca[k].centreX, cb[k].centreX);
        EXPECT_EQ(ca[k].centreY, cb[k].centreY);
        EXPECT_EQ(ca[k].angle, cb[k].angle);
        seedMatters = seedMatters || k >= cc.size() || ca[k].centreX != cc[k].centreX;
        stiff += ca[k].stiffnessScale == 10.0;
    }
    EXPECT_TRUE(seedMatters);
    EXPECT_EQ(stiff, 3);  // round(0.2 x 15)
    // Membranes of different cells at least one spacing apart (periodic images included), and
    // one spacing from the plates at y = 0 and 20 um.
    const auto& ps = a.particles;
    const Real dx = a.spec.channel.spacing;
    Real closest = 1, wall = 1;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.phaseOf(i) != Phase::Membrane) continue;
        wall = std::min({wall, ps.y[i], a.spec.channel.width - ps.y[i]});
        for (std::size_t j = i + 1; j < ps.size(); ++j)
            if (ps.phaseOf(j) == Phase::Membrane && ps.cell[j] != ps.cell[i])
                closest = std::min(closest, std::hypot(a.params.box.wrapDx(ps.x[i] - ps.x[j]), ps.y[i] - ps.y[j]));
    }
    EXPECT_GE(closest, dx);
    EXPECT_GE(wall, dx);
}

TEST(ManyCells, TwoCellsOnePeriodApartFollowTheOneCellCase) {
    // cases/shear.toml is periodic over 12 um: one cell there is a row of cells 12 um apart.
    // The same channel 24 um long with two [[cell]] tables 12 um apart is the same system (the
    // lattice too); the sums run in another order, so it agrees to round-off grown over the
    // run. Issue 13 asks for 1 % between far-apart cells and the single-cell result; after 1,000
    // steps (8.7 us) the metrics agree far better (measured: D.I. 0.559141664569 in all three,
    // inclination 2.5995474146e-4 rad and 2.5995474146e-4 less 1e-17).
    const std::string text = slurp(kCases + "shear.toml");
    std::string pair = text;
    const auto at = pair.find("orientation = \"along\"");
    pair.erase(at, pair.find('\n', at) - at);
    pair += "\n[[cell]]\ncentre = [6.0e-6, 3.5e-6]\nangle = 0.0\n\n[[cell]]\ncentre = [18.0e-6, 3.5e-6]\nangle = 0.0\n";
    const auto one = scenario::Case::fromString(text, "shear.toml").spec();
    const auto two = scenario::Case::fromString(pair, "shear_pair.toml", {"domain.length=24e-6"}).spec();
    auto metrics = [](const scenario::CaseSpec& spec, int steps) {
        auto scene = scenario::buildScene(spec);
        auto sim = scenario::makeSimulation(scene, std::move(scene.particles));
        sim->initialise();
        for (int k = 0; k < steps; ++k) sim->step();
        std::vector<analysis::CellMetrics> m;
        for (std::size_t c = 0; c < scene.cells.size(); ++c) {
            analysis::CellTracker t(scene.cells[c].firstId, scene.cells[c].membraneCount, 0.5 * spec.channel.width,
                                    static_cast<std::int32_t>(c));
            m.push_back(t.measure(sim->particles(), sim->params().box, sim->indexOfId()));
        }
        return m;
    };
    const auto ref = metrics(one, 1000), got = metrics(two, 1000);
    ASSERT_EQ(got.size(), 2u);
    for (std::size_t c = 0; c < 2; ++c) {
        const Real shift = c == 0 ? 0.0 : 12e-6;
        EXPECT_NEAR(got[c].centroid.x - shift, ref[0].centroid.x, 0.01 * ref[0].length) << c;
        EXPECT_NEAR(got[c].centroid.y, ref[0].centroid.y, 0.01 * ref[0].width) << c;
        EXPECT_NEAR(got[c].area / ref[0].area, 1.0, 0.01) << c;
        EXPECT_NEAR(got[c].deformationIndex / ref[0].deformationIndex, 1.0, 0.01) << c;
        EXPECT_NEAR(got[c].inclination, ref[0].inclination, 0.01) << c;
        EXPECT_NEAR(got[c].taggedMaterialAngle, ref[0].taggedMaterialAngle, 0.01) << c;
        EXPECT_EQ(got[c].wrongSide, 0);
        std::printf("cell %zu: D.I. %.12g (one cell %.12g), inclination %.12g (%.12g)\n", c, got[c].deformationIndex,
                    ref[0].deformationIndex, got[c].inclination, ref[0].inclination);
    }
}

namespace {
/// Two cells side by side on the axis of a channel at rest, 0.6 um (3 dx) apart, thrown at each
/// other at +-u (their membranes and cytoplasm); the smallest distance between membrane
/// particles of different cells over `steps` steps, and the largest wrong-side count.
std::pair<Real, int> throwTogether(const std::string& contact, Real u, int steps) {
    std::string text = slurp(kCases + "two_cells_shear.toml");
    for (const char* from : {"centre = [7.0e-6, 6.3e-6]", "centre = [17.0e-6, 3.7e-6]"}) {
        const auto at = text.find(from);
        text.replace(at, std::string(from).size(),
                     from[10] == '7' ? "centre = [8.0e-6, 5.0e-6]" : "centre = [15.82e-6, 5.0e-6]");
    }
    const auto spec = scenario::Case::fromString(text, "two_cells_thrown.toml",
                                                 {"membrane.contact_repulsion=" + contact, "fluid.sound_speed=2.0", "walls.top_velocity=0",
                                                  "walls.bottom_velocity=0"}).spec();
    auto scene = scenario::buildScene(spec);
    for (std::size_t i = 0; i < scene.particles.size(); ++i)
        if (scene.particles.cell[i] >= 0) scene.particles.vx[i] = scene.particles.cell[i] == 0 ? u : -u;
    const auto cells = scene.cells;
    auto sim = scenario::makeSimulation(scene, std::move(scene.particles));
    sim->initialise();
    Real closest = 1;
    int wrong = 0;
    std::vector<analysis::CellTracker> trackers;
    for (std::size_t c = 0; c < 2; ++c)
        trackers.emplace_back(cells[c].firstId, cells[c].membraneCount, 5e-6, static_cast<std::int32_t>(c));
    for (int k = 1; k <= steps; ++k) {
        sim->step();
        if (k % 20) continue;
        const auto& ps = sim->particles();
        const auto& idx = sim->indexOfId();
        for (std::size_t a = 0; a < cells[0].membraneCount; ++a)
            for (std::size_t b = 0; b < cells[1].membraneCount; ++b) {
                const auto i = idx[a], j = idx[static_cast<std::size_t>(cells[1].firstId) + b];
                closest = std::min(closest, std::hypot(sim->params().box.wrapDx(ps.x[i] - ps.x[j]), ps.y[i] - ps.y[j]));
            }
        for (auto& t : trackers) wrong = std::max(wrong, t.measure(ps, sim->params().box, idx).wrongSide);
    }
    return {closest, wrong};
}
}  // namespace

TEST(ManyCells, TwoCellsThrownAtEachOtherInPlasmaDoNotCross) {
    // Rim to rim 0.22 um (1.1 dx: the clearance leaves no plasma site between them), thrown at
    // each other at 2 x 0.2 m/s (100x the cases' speeds; c = 2 m/s), 900 steps (7.8 us). The
    // membranes do not cross and nothing gets inside either cell. Measured: the closest
    // membrane particles of the two cells stay 1.036 dx apart, with the contact term and
    // without it (D = 0) alike: the SPH pressure between membrane particles holds them at about
    // a spacing, and the contact (r0 = dx) is the backstop that the ring test
    // (MembraneContact.TwoRingsDrivenIntoEachOtherDoNotCross) shows acting alone.
    for (const char* contact : {"auto", "0"}) {
        const auto [closest, wrong] = throwTogether(contact, 0.2, 900);
        std::printf("contact_repulsion %s: closest membrane-membrane distance %.3f dx, wrong side %d\n", contact,
                    closest / 0.2e-6, wrong);
        EXPECT_EQ(wrong, 0) << contact;
        EXPECT_GT(closest, 0.5 * 0.2e-6) << contact;
    }
}
