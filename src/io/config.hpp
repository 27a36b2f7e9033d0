#pragma once
/// \file Typed, validated access to a TOML case file (STYLE.md habit 6).
///
/// Every value is read once through a typed getter that states its default and its constraint;
/// the getter records the value actually used, so `resolvedToml()` is the whole configuration
/// with every default filled in. `finish()` rejects any key that no getter asked for, with a
/// suggestion. All errors are UserError with one line: "FILE: KEY = VALUE: what was expected".
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.hpp"

namespace rbcsph::io {

/// Closed/open interval constraint for a number; the default accepts any finite value.
struct Bounds {
    Real min = -std::numeric_limits<Real>::infinity();
    Real max = std::numeric_limits<Real>::infinity();
    bool minExclusive = false;
    bool maxExclusive = false;

    static Bounds positive() { return {0.0, std::numeric_limits<Real>::infinity(), true, false}; }
    static Bounds nonNegative() { return {0.0, std::numeric_limits<Real>::infinity(), false, false}; }
    static Bounds closed(Real lo, Real hi) { return {lo, hi, false, false}; }
    /// Human-readable constraint, e.g. "a number > 0".
    std::string describe() const;
    bool contains(Real v) const;
};

class Config {
public:
    /// Parse a TOML file. Missing file or syntax error -> UserError naming the file and line.
    static Config fromFile(const std::filesystem::path& file);
    /// Parse TOML text; `sourceName` is used in messages (e.g. "<defaults>").
    static Config fromString(std::string_view text, std::string sourceName);

    Config(Config&&) noexcept;
    Config& operator=(Config&&) noexcept;
    ~Config();

    /// Apply one command-line override "section.key=value"; value is parsed as a TOML value
    /// (numbers, true/false, "strings" or bare words taken as strings). A segment "name[i]"
    /// addresses the i-th table of an existing array of tables (e.g. wall[0].severity=0.3).
    void applyOverride(std::string_view assignment);

    /// Dotted key, e.g. "fluid.spacing". Missing key -> default; wrong type or out of bounds ->
    /// UserError. Integers are accepted where a Real is expected.
    Real real(std::string_view key, Real def, Bounds bounds = {});
    /// A required number (no default).
    Real requiredReal(std::string_view key, Bounds bounds = {});
    /// A number or the string "auto" (returned as std::nullopt). Default is "auto" when
    /// `def` is nullopt.
    std::optional<Real> realOrAuto(std::string_view key, std::optional<Real> def, Bounds bounds = {});
    long long integer(std::string_view key, long long def, long long min, long long max);
    bool boolean(std::string_view key, bool def);
    /// A string; if `allowed` is not empty the value must be one of them.
    std::string string(std::string_view key, std::string def, const std::vector<std::string>& allowed = {});
    /// A list of strings (each checked against `allowed` when not empty).
    std::vector<std::string> stringList(std::string_view key, std::vector<std::string> def,
                                        const std::vector<std::string>& allowed = {});
    /// A point [x, y]: an array of exactly two numbers, each within `bounds`. Required.
    Vec2 requiredVec2(std::string_view key, Bounds bounds = {});
    /// A file name (a string), required. A relative name is taken relative to the folder of the
    /// case file (fromFile; the working directory for fromString); the resolved configuration
    /// records the absolute path, so that a resumed run finds the same file.
    std::filesystem::path requiredPath(std::string_view key);
    /// How many tables the array of tables `key` holds ([[key]] sections; 0 when absent). Their
    /// keys are read as "key[i].name" by the getters above. UserError if `key` is something else.
    std::size_t tableCount(std::string_view key);
    /// True if the key is present in the file or overrides (does not mark it as used).
    bool has(std::string_view key) const;

    /// Throw UserError for the first key present in the input that no getter consumed.
    void finish() const;
    /// The configuration as used (every key read, with its value or default), as TOML text.
    std::string resolvedToml() const;
    /// The file name (or source name) for messages.
    const std::string& source() const;

    /// Throw a UserError "SOURCE: KEY = VALUE: MESSAGE" (for cross-key checks done by callers).
    [[noreturn]] void fail(std::string_view key, std::string_view message) const;

private:
    struct Impl;
    explicit Config(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace rbcsph::io
