// `rbcsph relax` end to end: bad input is exit code 2 with nothing written; a good case writes
// the documented run directory and its shape can be loaded back.
#include <gtest/gtest.h>
#include <unistd.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "membrane/ring_shape.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("rbcsph_test_relax_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    return d;
}

/// Run `rbcsph relax ARGS`, return the exit code; stderr goes to `err`.
int relax(const std::string& args, const fs::path& err) {
    const std::string cmd = std::string("'") + RBCSPH_BINARY + "' relax " + args + " > /dev/null 2> '" +
                            err.string() + "'";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& f) {
    std::ifstream in(f);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST(RelaxCli, BadInputIsExitCodeTwoAndWritesNothing) {
    const fs::path err = fs::temp_directory_path() / ("rbcsph_test_relax_err_" + std::to_string(::getpid()) + ".txt");
    const struct {
        const char* set;
        const char* mentions;  // the message names the key
    } cases[] = {
        {"membrane.kb=-1e-12", "membrane.kb"},
        {"membrane.kl=-3e-12", "membrane.kl"},
        {"membrane.ks=0", "membrane.ks"},
        {"membrane.particles=2", "membrane.particles"},
        {"membrane.area_fraction=1.2", "membrane.area_fraction"},
        {"membrane.preset=table-2", "membrane.preset"},
        {"membrane.stiffnes=1", "membrane.stiffnes"},
        {"relax.method=newton", "relax.method"},
    };
    for (const auto& c : cases) {
        const fs::path out = scratch("bad");
        EXPECT_EQ(relax("--out '" + out.string() + "' --set " + c.set, err), 2) << c.set;
        EXPECT_FALSE(fs::exists(out)) << c.set;
        const std::string msg = slurp(err);
        EXPECT_NE(msg.find(c.mentions), std::string::npos) << c.set << ": " << msg;
        // One clear line.
        EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
    }
    // A missing case file and a missing --out are bad input too.
    EXPECT_EQ(relax("/nonexistent/case.toml --out '" + scratch("x").string() + "'", err), 2);
    EXPECT_EQ(relax("", err), 2);
    fs::remove(err);
}

TEST(RelaxCli, WritesTheRunDirectoryAndRefusesToOverwrite) {
    const fs::path out = scratch("ok");
    const fs::path err = fs::temp_directory_path() / ("rbcsph_test_relax_err2_" + std::to_string(::getpid()) + ".txt");
    const std::string caseFile = std::string(RBCSPH_SOURCE_DIR) + "/cases/rbc_rest.toml";
    ASSERT_EQ(relax("'" + caseFile + "' --out '" + out.string() + "' --set output.plots=false", err), 0)
        << slurp(err);
    for (const char* f : {"config.resolved.toml", "run.json", "shape.csv", "energy.csv",
                          "summary.json", "shape.vtp"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    const auto ring = rbcsph::membrane::loadShape(out / "shape.csv");
    EXPECT_EQ(ring.size(), 88u);
    const std::string summary = slurp(out / "summary.json");
    EXPECT_NE(summary.find("\"converged\": true"), std::string::npos);
    EXPECT_NE(slurp(out / "energy.csv").find("total_energy [J/m]"), std::string::npos);
    // The resolved configuration reproduces the run.
    EXPECT_NE(slurp(out / "config.resolved.toml").find("preset = 'section-2.1'"), std::string::npos);
    // Not empty and no --overwrite: exit 2, contents untouched.
    EXPECT_EQ(relax("--out '" + out.string() + "'", err), 2);
    EXPECT_TRUE(fs::exists(out / "shape.csv"));
    fs::remove_all(out);
    fs::remove(err);
}

TEST(RelaxCli, MakesFiguresWhenPythonAndMatplotlibAreThere) {
    if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "/usr/bin/python3 with matplotlib not available";
    const fs::path out = scratch("fig");
    const fs::path err = fs::temp_directory_path() / ("rbcsph_test_relax_err3_" + std::to_string(::getpid()) + ".txt");
    ASSERT_EQ(relax("--out '" + out.string() + "' --set relax.method=dynamics", err), 0) << slurp(err);
    EXPECT_TRUE(fs::exists(out / "shape.png"));
    EXPECT_TRUE(fs::exists(out / "energy.png"));
    EXPECT_NE(slurp(out / "energy.csv").find("time [s]"), std::string::npos);
    fs::remove_all(out);
    fs::remove(err);
}
