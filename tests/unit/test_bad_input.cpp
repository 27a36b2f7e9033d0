/// Hostile input (issue 6 item 4, issue 2's bad-input table): the rbcsph program is run on every
/// malformed case of tests/data/bad_cases (listed with its expected message in expected.tsv),
/// and on bad command lines and output directories. Each must give exit code 2, exactly one line
/// on stderr naming the fault, no crash, and no output directory created or changed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(RBCSPH_SOURCE_DIR) / "tests/data/bad_cases";
const fs::path kGoodCase = fs::path(RBCSPH_SOURCE_DIR) / "cases/poiseuille_startup.toml";

/// Shell-quote one argument.
std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

struct Outcome {
    bool signalled = false;  ///< killed by a signal (a crash)
    int exitCode = -1;
    std::string err;         ///< everything written on stderr
    std::size_t lines() const { return static_cast<std::size_t>(std::count(err.begin(), err.end(), '\n')); }
};

/// Run rbcsph with `args` (already quoted), stdout discarded, stderr captured. `exec` makes the
/// shell replace itself, so a signal that kills rbcsph is seen as such by pclose.
Outcome runRbcsph(const std::string& args) {
    Outcome o;
    const std::string cmd = "exec " + quote(RBCSPH_BINARY) + " " + args + " 2>&1 >/dev/null";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) return o;
    char buf[4096];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, pipe)) > 0) o.err.append(buf, got);
    const int st = ::pclose(pipe);
    o.signalled = WIFSIGNALED(st);
    o.exitCode = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return o;
}

/// The contract for bad input: exit 2, no signal, one line "rbcsph: error: ..." holding `expect`.
void expectUserError(const Outcome& o, const std::string& expect, const std::string& what) {
    EXPECT_FALSE(o.signalled) << what << ": crashed (signal); stderr: " << o.err;
    EXPECT_EQ(o.exitCode, 2) << what << ": bad input must exit with 2; stderr: " << o.err;
    EXPECT_EQ(o.lines(), 1u) << what << ": exactly one line on stderr, got: " << o.err;
    EXPECT_EQ(o.err.rfind("rbcsph: error: ", 0), 0u) << what << ": the line starts with 'rbcsph: error: ': " << o.err;
    EXPECT_NE(o.err.find(expect), std::string::npos) << what << ": the message names '" << expect << "': " << o.err;
}

/// A fresh scratch directory for one test.
class Scratch {
public:
    Scratch() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = std::string(info->test_suite_name()) + "_" + info->name();
        std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
        dir_ = fs::temp_directory_path() / ("rbcsph_bad_input_" + std::to_string(::getpid()) + "_" + name);
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    ~Scratch() {
        std::error_code ec;
        fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
        fs::remove_all(dir_, ec);
    }
    const fs::path& path() const { return dir_; }

private:
    fs::path dir_;
};

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

struct BadCase {
    std::string file;
    int exitCode = 0;
    std::string expect;  ///< substring of the message
    std::string fault;   ///< what is wrong, for the report
};

std::vector<BadCase> readManifest() {
    std::vector<BadCase> rows;
    std::ifstream in(kCorpus / "expected.tsv");
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> col;
        std::stringstream ls(line);
        for (std::string c; std::getline(ls, c, '\t');) col.push_back(c);
        BadCase b;
        b.file = col.size() > 0 ? col[0] : "";
        b.exitCode = col.size() > 1 ? std::stoi(col[1]) : -1;
        b.expect = col.size() > 2 ? col[2] : "";
        b.fault = col.size() > 3 ? col[3] : "";
        rows.push_back(b);
    }
    return rows;
}

// --- the corpus -------------------------------------------------------------------------------

TEST(BadInputCorpus, ManifestListsEveryFileAndAtLeastFifty) {
    const auto rows = readManifest();
    std::set<std::string> listed;
    for (const auto& r : rows) {
        EXPECT_TRUE(listed.insert(r.file).second) << r.file << " is listed once";
        EXPECT_TRUE(fs::is_regular_file(kCorpus / r.file)) << r.file << " exists";
        EXPECT_EQ(r.exitCode, 2) << r.file << ": every malformed case is bad input";
        EXPECT_FALSE(r.expect.empty()) << r.file << ": a message substring is required";
    }
    for (const auto& e : fs::directory_iterator(kCorpus)) {
        if (e.path().extension() != ".toml") continue;
        EXPECT_TRUE(listed.count(e.path().filename().string())) << e.path() << " is in expected.tsv";
    }
    EXPECT_GE(rows.size(), 50u) << "issue 6 asks for at least 50 malformed case files";
}

class BadCaseFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCaseFile, ExitTwoWithOneLineAndNoOutput) {
    const BadCase& c = GetParam();
    Scratch s;
    const fs::path out = s.path() / "out";
    const fs::path file = kCorpus / c.file;
    const Outcome o = runRbcsph("run " + quote(file.string()) + " --out " + quote(out.string()) + " --no-plots");
    expectUserError(o, c.expect, c.file + " (" + c.fault + ")");
    EXPECT_NE(o.err.find(c.file), std::string::npos) << "the message names the case file: " << o.err;
    EXPECT_FALSE(fs::exists(out)) << c.file << ": the output directory must not be created for an invalid case";
    EXPECT_EQ(o.exitCode, c.exitCode) << "exit code listed in expected.tsv";
}

std::string caseName(const ::testing::TestParamInfo<BadCase>& info) {
    std::string n = fs::path(info.param.file).stem().string();
    std::replace_if(n.begin(), n.end(), [](char ch) { return !std::isalnum(static_cast<unsigned char>(ch)); }, '_');
    return n;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadCaseFile, ::testing::ValuesIn(readManifest()), caseName);

// --- the command line and the output directory ------------------------------------------------

TEST(BadInputCli, ExistingNonEmptyOutputIsNotTouched) {
    Scratch s;
    const fs::path out = s.path() / "out";
    fs::create_directories(out / "frames");
    std::ofstream(out / "keep.txt") << "precious results\n";
    const Outcome o = runRbcsph("run " + quote(kGoodCase.string()) + " --out " + quote(out.string()) + " --no-plots");
    expectUserError(o, "--overwrite", "existing output without --overwrite");
    EXPECT_EQ(readFile(out / "keep.txt"), "precious results\n") << "the existing file is untouched";
    EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}), 2)
        << "nothing was added to the existing directory";
    EXPECT_TRUE(fs::is_directory(out / "frames"));
}

TEST(BadInputCli, InvalidCaseWithOverwriteLeavesOutputIntact) {
    // --overwrite clears only after the whole case is valid: a typo must not cost old results.
    Scratch s;
    const fs::path out = s.path() / "out";
    fs::create_directories(out);
    std::ofstream(out / "keep.txt") << "old run\n";
    const Outcome o = runRbcsph("run " + quote((kCorpus / "bad_eos.toml").string()) + " --out " +
                                quote(out.string()) + " --overwrite --no-plots");
    expectUserError(o, "fluid.eos", "invalid case with --overwrite");
    EXPECT_EQ(readFile(out / "keep.txt"), "old run\n");
}

TEST(BadInputCli, OutputUnderARegularFile) {
    Scratch s;
    const fs::path file = s.path() / "plain.txt";
    std::ofstream(file) << "not a directory\n";
    const Outcome o = runRbcsph("run " + quote(kGoodCase.string()) + " --out " + quote((file / "out").string()) +
                                " --no-plots");
    expectUserError(o, "cannot create output directory", "--out below a regular file");
    EXPECT_EQ(readFile(file), "not a directory\n");
}

TEST(BadInputCli, OutputIsARegularFile) {
    Scratch s;
    const fs::path file = s.path() / "plain.txt";
    std::ofstream(file) << "data\n";
    const Outcome o = runRbcsph("run " + quote(kGoodCase.string()) + " --out " + quote(file.string()) + " --no-plots");
    expectUserError(o, "not a directory", "--out naming a regular file");
    EXPECT_EQ(readFile(file), "data\n") << "the file is not replaced";
}

TEST(BadInputCli, OutputUnderProc) {
    // /proc refuses mkdir even for root, so this is unwritable whoever runs the tests.
    const Outcome o = runRbcsph("run " + quote(kGoodCase.string()) + " --out /proc/rbcsph_no_such_dir/out --no-plots");
    expectUserError(o, "/proc/rbcsph_no_such_dir/out", "--out under /proc");
}

TEST(BadInputCli, MissingCaseFile) {
    Scratch s;
    const fs::path out = s.path() / "out";
    const Outcome o = runRbcsph("run " + quote((s.path() / "no_such_case.toml").string()) + " --out " +
                                quote(out.string()));
    expectUserError(o, "cannot open case file", "missing case file");
    EXPECT_FALSE(fs::exists(out));
}

TEST(BadInputCli, CaseFileIsADirectory) {
    Scratch s;
    const fs::path out = s.path() / "out";
    const Outcome o = runRbcsph("run " + quote(s.path().string()) + " --out " + quote(out.string()));
    expectUserError(o, "is a directory", "a directory as the case file");
    EXPECT_FALSE(fs::exists(out));
}

TEST(BadInputCli, BadSetSyntax) {
    Scratch s;
    const fs::path out = s.path() / "out";
    const std::string head = "run " + quote(kGoodCase.string()) + " --out " + quote(out.string()) + " --no-plots ";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"timeend", "--set timeend"},               // no '='
        {"=1", "--set =1"},                         // no key
        {"end=1", "--set end=1"},                   // no section
        {"time..end=1", "--set time..end=1"},       // empty segment
        {"time.end=", "time.end"},                  // empty value: not a number
        {"time.end=abc", "time.end = \"abc\""},     // a word for a number
        {"time.end=[1,2]", "time.end"},             // an array for a number
        {"time.end.x=1", "--set time.end.x=1"},     // below a number
        {"nosuch.key=1", "nosuch.key"},             // unknown key
        {"fluid.spacing=1e-9", "limits.max_particles"},  // valid syntax, too many particles
    };
    for (const auto& [set, expect] : cases) {
        const Outcome o = runRbcsph(head + "--set " + quote(set));
        expectUserError(o, expect, "--set " + set);
        EXPECT_FALSE(fs::exists(out)) << "--set " << set << ": nothing written";
    }
}

TEST(BadInputCli, UsageErrorsAreOneLine) {
    Scratch s;
    const fs::path out = s.path() / "out";
    const std::string good = quote(kGoodCase.string());
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"run " + good, "--out"},                                              // --out missing
        {"run --out " + quote(out.string()), "case"},                          // case missing
        {"run " + good + " --out " + quote(out.string()) + " --bogus", "--bogus"},
        {"run " + good + " --out " + quote(out.string()) + " --threads 0", "--threads"},
        {"", "subcommand"},
        {"frobnicate", "subcommand"},                                          // CLI11 reports the missing subcommand
    };
    for (const auto& [args, expect] : cases) {
        const Outcome o = runRbcsph(args);
        expectUserError(o, expect, "rbcsph " + args);
        EXPECT_FALSE(fs::exists(out));
    }
}

}  // namespace
