/// Unit tests of io::Config: typed getters, defaults recorded in the resolved TOML, bounds,
/// "auto", command-line overrides, unknown keys with suggestions, and the one-line message
/// "FILE: KEY = VALUE: what was expected" (issue 2, item 3).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "io/config.hpp"

namespace rbcsph::io {
namespace {

/// Run `f` and return the UserError message it throws; fail the test if it does not throw.
template <class F>
std::string userErrorOf(F&& f) {
    try {
        f();
    } catch (const UserError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected a UserError";
    return {};
}

bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

TEST(Config, DefaultsAreRecordedInResolvedToml) {
    Config cfg = Config::fromString("[fluid]\nspacing = 0.5\n", "t.toml");
    EXPECT_EQ(cfg.real("fluid.spacing", 1.0), 0.5) << "a present key overrides the default";
    EXPECT_EQ(cfg.real("fluid.density", 1025.0), 1025.0) << "a missing key takes the default";
    EXPECT_EQ(cfg.integer("limits.max_particles", 7, 1, 10), 7);
    EXPECT_EQ(cfg.string("fluid.eos", "linear", {"linear", "tait"}), "linear");
    EXPECT_TRUE(cfg.boolean("output.frames", true));
    cfg.finish();

    // The resolved TOML must parse again and hold every key read, defaults included, so a run
    // can be repeated from config.resolved.toml alone.
    Config again = Config::fromString(cfg.resolvedToml(), "resolved");
    EXPECT_EQ(again.real("fluid.spacing", -1.0), 0.5);
    EXPECT_EQ(again.real("fluid.density", -1.0), 1025.0) << "the default must be written out";
    EXPECT_EQ(again.integer("limits.max_particles", -1, -1, 10), 7);
    EXPECT_EQ(again.string("fluid.eos", "none"), "linear");
    EXPECT_TRUE(again.boolean("output.frames", false));
    EXPECT_NO_THROW(again.finish()) << "the resolved file holds exactly the keys read";
}

TEST(Config, IntegerIsAcceptedWhereARealIsExpected) {
    Config cfg = Config::fromString("[domain]\nlength = 3\n", "t.toml");
    EXPECT_EQ(cfg.real("domain.length", 0.0), 3.0) << "TOML 3 (integer) must read as 3.0";
}

TEST(Config, RealIsAcceptedAsIntegerOnlyWhenWhole) {
    Config cfg = Config::fromString("a.n = 4.0\na.m = 4.5\n", "t.toml");
    EXPECT_EQ(cfg.integer("a.n", 0, 0, 10), 4) << "4.0 is a whole number";
    const std::string msg = userErrorOf([&] { cfg.integer("a.m", 0, 0, 10); });
    EXPECT_TRUE(contains(msg, "a.m = 4.5")) << msg;
    EXPECT_TRUE(contains(msg, "an integer in [0, 10]")) << msg;
}

TEST(Config, BoundsAreEnforcedWithTheirDescription) {
    Config cfg = Config::fromString("x.zero = 0\nx.neg = -1e-3\nx.big = 3.0\nx.edge = 1.0\n", "b.toml");
    EXPECT_TRUE(contains(userErrorOf([&] { cfg.real("x.zero", 1.0, Bounds::positive()); }), "expected a number > 0"))
        << "0 is not positive";
    EXPECT_TRUE(contains(userErrorOf([&] { cfg.real("x.neg", 1.0, Bounds::nonNegative()); }), "a number >= 0"));
    EXPECT_TRUE(contains(userErrorOf([&] { cfg.real("x.big", 1.0, Bounds::closed(1.0, 2.0)); }), "a number in [1, 2]"));
    EXPECT_EQ(cfg.real("x.edge", 0.0, Bounds::closed(1.0, 2.0)), 1.0) << "a closed interval includes its ends";
    const Bounds open{0.0, 1.0, true, true};
    EXPECT_TRUE(contains(userErrorOf([&] { cfg.real("x.edge", 0.0, open); }), "(0, 1)"))
        << "an open interval excludes its ends";
    // The default is checked too: a bad built-in default is a bug that must not pass silently.
    EXPECT_TRUE(contains(userErrorOf([&] { cfg.real("x.missing", -5.0, Bounds::positive()); }), "x.missing"));
}

TEST(Config, NanAndInfinityAreRejectedEvenWithoutBounds) {
    Config cfg = Config::fromString("v.a = nan\nv.b = inf\nv.c = -inf\n", "n.toml");
    for (const char* key : {"v.a", "v.b", "v.c"}) {
        const std::string msg = userErrorOf([&] { cfg.real(key, 0.0); });
        EXPECT_TRUE(contains(msg, key)) << "the message names the key: " << msg;
        EXPECT_TRUE(contains(msg, "a finite number")) << msg;
    }
}

TEST(Config, AutoOrNumber) {
    Config cfg = Config::fromString("[time]\ndt = \"auto\"\n[fluid]\nsound_speed = 2\n", "a.toml");
    EXPECT_FALSE(cfg.realOrAuto("time.dt", 1e-9, Bounds::positive()).has_value()) << "\"auto\" gives nullopt";
    const auto c = cfg.realOrAuto("fluid.sound_speed", std::nullopt, Bounds::positive());
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(*c, 2.0);
    EXPECT_FALSE(cfg.realOrAuto("fluid.missing", std::nullopt).has_value()) << "a nullopt default means auto";
    EXPECT_EQ(cfg.realOrAuto("fluid.missing2", 4.0).value_or(-1), 4.0);
    cfg.finish();
    // "auto" is what the resolved file records for an automatic value.
    Config again = Config::fromString(cfg.resolvedToml(), "resolved");
    EXPECT_EQ(again.string("time.dt", ""), "auto");
    EXPECT_EQ(again.string("fluid.missing", ""), "auto");
}

TEST(Config, AutoOrNumberRejectsOtherStrings) {
    Config cfg = Config::fromString("fluid.sound_speed = \"fast\"\n", "a.toml");
    const std::string msg = userErrorOf([&] { cfg.realOrAuto("fluid.sound_speed", std::nullopt, Bounds::positive()); });
    EXPECT_EQ(msg, "a.toml: fluid.sound_speed = \"fast\": expected \"auto\" or a number > 0");
}

TEST(Config, OverridesReplaceAndAddKeys) {
    Config cfg = Config::fromString("[time]\nend = 1.0\n", "o.toml");
    cfg.applyOverride("time.end=0.25");
    cfg.applyOverride("fluid.eos = tait");        // a bare word is taken as a string
    cfg.applyOverride("fluid.sound_speed=\"auto\"");
    cfg.applyOverride("output.frames=false");
    EXPECT_EQ(cfg.real("time.end", 0.0), 0.25) << "the override wins over the file";
    EXPECT_EQ(cfg.string("fluid.eos", "linear"), "tait");
    EXPECT_FALSE(cfg.realOrAuto("fluid.sound_speed", 1.0).has_value());
    EXPECT_FALSE(cfg.boolean("output.frames", true));
    EXPECT_NO_THROW(cfg.finish());
}

TEST(Config, BadOverrideSyntaxIsAUserError) {
    Config cfg = Config::fromString("[time]\nend = 1.0\n", "o.toml");
    for (const char* bad : {"time.end", "=3", "end=3", "time.end.x=3", ".end=3", "time.=3", "time..end=3"}) {
        const std::string msg = userErrorOf([&] { cfg.applyOverride(bad); });
        EXPECT_TRUE(contains(msg, "--set")) << "names the option for '" << bad << "': " << msg;
    }
}

TEST(Config, UnknownKeyIsRejectedWithASuggestion) {
    Config cfg = Config::fromString("[fluid]\nspacing = 1\nviscosty = 1e-3\n", "u.toml");
    cfg.real("fluid.spacing", 1.0);
    cfg.real("fluid.viscosity", 1e-3);
    const std::string msg = userErrorOf([&] { cfg.finish(); });
    EXPECT_TRUE(contains(msg, "u.toml: fluid.viscosty = 0.001: unknown key")) << msg;
    EXPECT_TRUE(contains(msg, "did you mean 'fluid.viscosity'?")) << msg;
}

TEST(Config, MisspeltSectionIsRejected) {
    Config cfg = Config::fromString("[fluids]\nspacing = 1\n", "s.toml");
    cfg.real("fluid.spacing", 1.0);
    const std::string msg = userErrorOf([&] { cfg.finish(); });
    EXPECT_TRUE(contains(msg, "fluids.spacing")) << msg;
    EXPECT_TRUE(contains(msg, "did you mean 'fluid.spacing'?")) << msg;
}

TEST(Config, EmptyUnknownSectionIsRejected) {
    // An empty misspelt section has no leaves; it must still not pass silently.
    Config cfg = Config::fromString("[fluid]\nspacing = 1\n[walss]\n", "e.toml");
    cfg.real("fluid.spacing", 1.0);
    const std::string msg = userErrorOf([&] { cfg.finish(); });
    EXPECT_TRUE(contains(msg, "walss")) << msg;
}

TEST(Config, QuotedDottedKeyIsNotMistakenForANestedKey) {
    // "fluid.spacing" = 2 is a top-level key whose name contains a dot; a getter for the nested
    // key fluid.spacing must not consume it.
    Config cfg = Config::fromString("\"fluid.spacing\" = 2\n[fluid]\nspacing = 1\n", "q.toml");
    EXPECT_EQ(cfg.real("fluid.spacing", 0.0), 1.0);
    const std::string msg = userErrorOf([&] { cfg.finish(); });
    EXPECT_TRUE(contains(msg, "unknown key")) << msg;
}

TEST(Config, WrongTypeMessageNamesFileKeyValueAndConstraint) {
    Config cfg = Config::fromString("[fluid]\nspacing = \"small\"\neos = 3\nframes = 1\n", "case.toml");
    EXPECT_EQ(userErrorOf([&] { cfg.real("fluid.spacing", 1.0, Bounds::positive()); }),
              "case.toml: fluid.spacing = \"small\": expected a number > 0, got a string");
    EXPECT_EQ(userErrorOf([&] { cfg.string("fluid.eos", "linear"); }),
              "case.toml: fluid.eos = 3: expected a string, got an integer");
    EXPECT_EQ(userErrorOf([&] { cfg.boolean("fluid.frames", true); }),
              "case.toml: fluid.frames = 1: expected true or false, got an integer");
}

TEST(Config, BadEnumListsTheValidNames) {
    Config cfg = Config::fromString("fluid.eos = \"tiat\"\n", "e.toml");
    EXPECT_EQ(userErrorOf([&] { cfg.string("fluid.eos", "linear", {"linear", "tait"}); }),
              "e.toml: fluid.eos = \"tiat\": expected one of \"linear\", \"tait\"");
}

TEST(Config, MessagesAreOneLineEvenForMultiLineValues) {
    // A multi-line string or an inline table as the value must not break the one-line rule.
    Config cfg = Config::fromString("a.s = \"\"\"two\nlines\"\"\"\na.t = { x = 1, y = [1, 2] }\n", "m.toml");
    for (const char* key : {"a.s", "a.t"}) {
        const std::string msg = userErrorOf([&] { cfg.real(key, 0.0); });
        EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line for " << key << ": " << msg;
        EXPECT_TRUE(contains(msg, key)) << msg;
    }
}

TEST(Config, ArrayValuesAreShownWithoutTomlppsFormatter) {
    // toml++ 3.3's formatter computes static_cast<size_t>(log10(v)) for array elements: undefined
    // for |v| < 1, nan and INT64_MIN. The message is built by Config itself (found by the fuzzer).
    Config cfg = Config::fromString("a.v = [2.5e-5, -9223372036854775808, nan, { x = 0.5 }]\n", "v.toml");
    EXPECT_EQ(userErrorOf([&] { cfg.real("a.v", 0.0); }),
              "v.toml: a.v = [2.5e-05, -9223372036854775808, nan, { x = 0.5 }]: expected a finite number, got an array");
}

TEST(Config, NonAsciiIsAcceptedInStringsAndCommentsOnly) {
    // toml++ 3.3 reaches undefined behaviour on most non-ASCII characters where whitespace may
    // occur (found by the fuzzer; marzer/tomlplusplus issues 190 and 295). Config refuses those
    // places itself and accepts non-ASCII text where TOML allows it (and a byte-order mark).
    Config ok = Config::fromString(
        "\xEF\xBB\xBF# caf\xC3\xA9 \xCE\xBCm\na.s = \"\xC3\xA9\"\na.t = '''\xCE\xBC'''\n"
        "a.u = \"\"\"x\\\n  y \xC3\xA9\"\"\"\n",
        "ok.toml");
    EXPECT_EQ(ok.string("a.s", ""), "\xC3\xA9");
    EXPECT_EQ(ok.string("a.t", ""), "\xCE\xBC");
    EXPECT_EQ(ok.string("a.u", ""), "xy \xC3\xA9") << "a line-ending backslash followed by ASCII is fine";
    for (const char* bad : {"[doma\xD0\x99]\n", "a.x = 1 \xC2\xA7\n", "a.s = \"\"\"x\\\n   \xC2\xA7\"\"\"\n",
                            "a.s = \"\"\"\\\xC3\xA9\"\"\"\n"}) {
        const std::string msg = userErrorOf([&] { (void)Config::fromString(bad, "bad.toml"); });
        EXPECT_TRUE(contains(msg, "invalid TOML: non-ASCII")) << "refused before toml++ sees it: " << msg;
    }
    const std::string msg =
        userErrorOf([] { (void)Config::fromString("\n\na.s = \"\"\"x\\\n   \xC2\xA7\"\"\"\n", "l.toml"); });
    EXPECT_TRUE(contains(msg, "l.toml:4:")) << "the line of the character after the skipped line break: " << msg;
}

TEST(Config, InvalidTomlNamesTheLine) {
    const std::string msg = userErrorOf([] { (void)Config::fromString("[a]\nx = 1\ny = = 2\n", "bad.toml"); });
    EXPECT_TRUE(contains(msg, "bad.toml:3: invalid TOML")) << "file and line of the syntax error: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(Config, MissingRequiredKey) {
    Config cfg = Config::fromString("", "r.toml");
    EXPECT_EQ(userErrorOf([&] { cfg.requiredReal("domain.width", Bounds::positive()); }),
              "r.toml: domain.width: missing; expected a number > 0");
}

TEST(Config, MissingOrDirectoryFileIsAUserError) {
    namespace fs = std::filesystem;
    const fs::path missing = fs::temp_directory_path() / "rbcsph_test_config_no_such_file.toml";
    fs::remove(missing);
    EXPECT_TRUE(contains(userErrorOf([&] { (void)Config::fromFile(missing); }), "cannot open case file"));
    // A directory opens as a stream on Linux and reads as empty: it must be refused by name, not
    // parsed as an empty case.
    EXPECT_TRUE(contains(userErrorOf([&] { (void)Config::fromFile(fs::temp_directory_path()); }), "directory"));
}

TEST(Config, FailNamesTheValueOfAKeyPresentInTheFile) {
    Config cfg = Config::fromString("time.dt = 2.0\n", "f.toml");
    EXPECT_EQ(userErrorOf([&] { cfg.fail("time.dt", "must not exceed time.end"); }),
              "f.toml: time.dt = 2.0: must not exceed time.end");
}


TEST(Config, ArraysOfTablesPointsAndPaths) {
    // [[wall]] tables (issue 12): their keys are "wall[i].name"; a point is [x, y]; a file name
    // is taken relative to the case file and recorded absolute.
    const auto dir = std::filesystem::temp_directory_path() / ("rbcsph_config_walls_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    {
        std::ofstream(dir / "case.toml") << "[[wall]]\nshape = \"circle\"\ncentre = [1, 2.5]\n\n"
                                            "[[wall]]\nshape = \"polygon\"\nfile = \"outline.csv\"\n";
    }
    Config cfg = Config::fromFile(dir / "case.toml");
    ASSERT_EQ(cfg.tableCount("wall"), 2u);
    EXPECT_EQ(cfg.tableCount("nothing"), 0u);
    EXPECT_EQ(cfg.string("wall[0].shape", ""), "circle");
    const Vec2 c = cfg.requiredVec2("wall[0].centre");
    EXPECT_EQ(c, (Vec2{1.0, 2.5}));
    EXPECT_EQ(cfg.string("wall[1].shape", ""), "polygon");
    EXPECT_EQ(cfg.requiredPath("wall[1].file"), (std::filesystem::absolute(dir) / "outline.csv").lexically_normal());
    cfg.finish();
    // The resolved configuration holds the tables again, with the absolute path, and reads back.
    Config again = Config::fromString(cfg.resolvedToml(), "resolved");
    ASSERT_EQ(again.tableCount("wall"), 2u);
    EXPECT_EQ(again.requiredVec2("wall[0].centre"), c);
    EXPECT_EQ(again.requiredPath("wall[1].file"), (std::filesystem::absolute(dir) / "outline.csv").lexically_normal());
    std::filesystem::remove_all(dir);
}

TEST(Config, ArraysOfTablesRefuseWhatIsWrong) {
    Config bad = Config::fromString("[[wall]]\ncentre = [1, 2, 3]\n", "w.toml");
    EXPECT_TRUE(contains(userErrorOf([&] { bad.requiredVec2("wall[0].centre"); }),
                         "w.toml: wall[0].centre = [1, 2, 3]: expected an array of two numbers [x, y]"));
    Config cfg = Config::fromString("[[wall]]\nshape = \"circle\"\nradus = 1.0\n", "w.toml");
    cfg.string("wall[0].shape", "");
    cfg.real("wall[0].radius", 1.0);
    const std::string unknown = userErrorOf([&] { cfg.finish(); });
    EXPECT_TRUE(contains(unknown, "wall[0].radus")) << unknown;
    EXPECT_TRUE(contains(unknown, "did you mean 'wall[0].radius'")) << unknown;
    Config table = Config::fromString("[wall]\nshape = \"circle\"\n", "t.toml");
    EXPECT_TRUE(contains(userErrorOf([&] { table.tableCount("wall"); }), "expected [[wall]] tables"));
    // A misspelt [[walls]] is not silently ignored (its keys are unknown).
    Config typo = Config::fromString("[[walls]]\nshape = \"circle\"\n", "t.toml");
    EXPECT_EQ(typo.tableCount("wall"), 0u);
    EXPECT_TRUE(contains(userErrorOf([&] { typo.finish(); }), "walls[0].shape"));
}

TEST(Config, OverridesAddressExistingTablesOnly) {
    Config cfg = Config::fromString("[[wall]]\nseverity = 0.4\n", "o.toml");
    cfg.applyOverride("wall[0].severity=0");
    EXPECT_EQ(cfg.real("wall[0].severity", 1.0), 0.0);
    EXPECT_TRUE(contains(userErrorOf([&] { cfg.applyOverride("wall[3].severity=0"); }),
                         "is not one of the case's [[wall]] tables"));
    EXPECT_TRUE(contains(userErrorOf([&] { cfg.applyOverride("wall.severity[0]=0"); }), "expected section.key=value"));
}

}  // namespace

// Issue 14: [[region]] tables through the same arrays-of-tables reading as [[wall]] (issue 12):
// counted, each key typed, an override of a key inside one, the resolved TOML writing them back
// as [[region]] tables, an unknown key inside one refused with a suggestion.
TEST(Config, RegionTablesAreReadOverriddenAndResolved) {
    Config cfg = Config::fromString("[[region]]\nlo = [0, 1.5]\ndensity = 1000\n[[region]]\nlo = [2.0, 3.0]\n"
                                    "density = 5\n", "t.toml");
    cfg.applyOverride("region[1].density=7.5");
    ASSERT_EQ(cfg.tableCount("region"), 2u);
    EXPECT_EQ(cfg.requiredVec2("region[0].lo"), (Vec2{0.0, 1.5}));
    EXPECT_EQ(cfg.real("region[0].density", 1.0, Bounds::positive()), 1000.0);
    EXPECT_EQ(cfg.real("region[1].density", 1.0, Bounds::positive()), 7.5) << "the override";
    EXPECT_EQ(cfg.requiredVec2("region[1].lo").y, 3.0);
    EXPECT_EQ(cfg.string("region[1].shape", "box"), "box") << "a default inside a table";
    cfg.finish();
    Config back = Config::fromString(cfg.resolvedToml(), "resolved");
    ASSERT_EQ(back.tableCount("region"), 2u);
    EXPECT_EQ(back.real("region[1].density", 0.0), 7.5);
    EXPECT_EQ(back.string("region[1].shape", ""), "box");
    EXPECT_EQ(back.requiredVec2("region[0].lo").y, 1.5);
    Config typo = Config::fromString("[[region]]\ndensity = 1\nviscosty = 2\n", "t.toml");
    typo.tableCount("region");
    typo.real("region[0].density", 1.0);
    typo.real("region[0].viscosity", 1.0);
    const std::string msg = userErrorOf([&] { typo.finish(); });
    EXPECT_TRUE(contains(msg, "region[0].viscosty")) << msg;
    EXPECT_TRUE(contains(msg, "did you mean 'region[0].viscosity'")) << msg;
    Config notTables = Config::fromString("region = 5\n", "t.toml");
    EXPECT_TRUE(contains(userErrorOf([&] { notTables.tableCount("region"); }), "expected [[region]] tables"));
}

}  // namespace rbcsph::io
