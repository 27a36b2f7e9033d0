#include "io/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace rbcsph::io {

namespace {

/// The shortest of %.15g, %.16g, %.17g that reads back as `v` (0.9, not 0.90000000000000002).
std::string formatReal(Real v) {
    char b[40];
    for (int digits = 15; digits <= 17; ++digits) {
        std::snprintf(b, sizeof b, "%.*g", digits, v);
        if (std::strtod(b, nullptr) == v) break;
    }
    return b;
}

/// `s` made fit for a one-line message: control characters escaped (a value or key may hold a
/// newline), text longer than `kMax` characters cut (values only; names are kept whole).
std::string oneLine(std::string_view s, std::size_t kMax = std::string::npos) {
    std::string out;
    for (const char ch : s) {
        if (out.size() >= kMax) {
            out += "...";
            break;
        }
        const auto c = static_cast<unsigned char>(ch);
        if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else if (c < 0x20 || c == 0x7f) {
            char b[8];
            std::snprintf(b, sizeof b, "\\x%02x", c);
            out += b;
        } else out += ch;
    }
    return out;
}

constexpr std::size_t kMaxValueText = 80;

/// Append the TOML text of `n` on one line, stopping once `out` is longer than kMaxValueText.
/// Arrays and tables are written here rather than by toml++'s formatter: toml++ 3.3 estimates
/// their width with static_cast<size_t>(log10(v)), undefined for |v| < 1, inf, nan and INT64_MIN
/// (found by fuzz/fuzz_config.cpp with UBSan).
void appendNodeText(const toml::node& n, std::string& out) {
    if (out.size() > kMaxValueText) return;
    switch (n.type()) {
        case toml::node_type::string: out += '"' + *n.value<std::string>() + '"'; return;
        case toml::node_type::integer: out += std::to_string(*n.value<std::int64_t>()); return;
        case toml::node_type::boolean: out += *n.value<bool>() ? "true" : "false"; return;
        case toml::node_type::floating_point: {
            const double v = *n.value<double>();
            if (std::isnan(v)) out += "nan";
            else if (std::isinf(v)) out += v > 0 ? "inf" : "-inf";
            else {
                std::string t = formatReal(v);
                if (t.find_first_of(".e") == std::string::npos) t += ".0";  // keep it a TOML float
                out += t;
            }
            return;
        }
        case toml::node_type::array: {
            out += '[';
            bool first = true;
            for (const auto& e : *n.as_array()) {
                if (out.size() > kMaxValueText) return;
                if (!first) out += ", ";
                first = false;
                appendNodeText(e, out);
            }
            out += ']';
            return;
        }
        case toml::node_type::table: {
            out += "{ ";
            bool first = true;
            for (const auto& [k, v] : *n.as_table()) {
                if (out.size() > kMaxValueText) return;
                if (!first) out += ", ";
                first = false;
                out += std::string(k.str()) + " = ";
                appendNodeText(v, out);
            }
            out += " }";
            return;
        }
        default: {  // date, time, date-time
            std::ostringstream os;
            n.visit([&os](const auto& v) { os << v; });
            out += os.str();
            return;
        }
    }
}

/// Text of a node for messages (one line, at most about 80 characters).
std::string nodeText(const toml::node& n) {
    std::string raw;
    appendNodeText(n, raw);
    return oneLine(raw, kMaxValueText);
}

std::string nodeType(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::string: return "a string";
        case toml::node_type::integer: return "an integer";
        case toml::node_type::floating_point: return "a number";
        case toml::node_type::boolean: return "a boolean";
        case toml::node_type::array: return "an array";
        case toml::node_type::table: return "a table";
        default: return "a date/time";
    }
}

std::size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

/// A key segment that a dotted path can address: bare TOML key characters only. Any other key
/// (empty, or holding a dot, quote, bracket, space, ...) cannot be what a getter asked for.
bool isBareKey(std::string_view k) {
    if (k.empty()) return false;
    return std::all_of(k.begin(), k.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
}

/// A key segment "name" or "name[i]" (the i-th table of an array of tables): name, and i or -1.
/// Returns false if the segment is neither.
bool splitSegment(std::string_view seg, std::string& name, long long& index) {
    index = -1;
    const std::size_t open = seg.find('[');
    if (open == std::string_view::npos) {
        name = std::string(seg);
        return isBareKey(seg);
    }
    if (seg.size() < open + 3 || seg.back() != ']') return false;
    const std::string_view digits = seg.substr(open + 1, seg.size() - open - 2);
    if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return false;
    name = std::string(seg.substr(0, open));
    index = std::stoll(std::string(digits));
    return isBareKey(name);
}

/// Collect every leaf key "a.b.c" of a table, and every empty table (a section with no keys is
/// a leaf too, so that a misspelt empty section is not ignored). A segment that is not a bare
/// key is written quoted, so it can never equal a key that a getter used.
void collectLeaves(const toml::table& t, const std::string& prefix, std::vector<std::string>& out) {
    for (const auto& [k, v] : t) {
        const std::string seg = isBareKey(k.str()) ? std::string(k.str()) : '"' + std::string(k.str()) + '"';
        std::string key = prefix.empty() ? seg : prefix + "." + seg;
        const auto* sub = v.as_table();
        const auto* arr = v.as_array();
        if (sub && !sub->empty())
            collectLeaves(*sub, key, out);
        else if (arr && !arr->empty() && arr->is_array_of_tables())
            // [[key]] sections: their keys are "key[i].name".
            for (std::size_t i = 0; i < arr->size(); ++i) {
                const std::string item = key + "[" + std::to_string(i) + "]";
                const auto* item_t = arr->get(i)->as_table();
                if (item_t->empty()) out.push_back(item);
                else collectLeaves(*item_t, item, out);
            }
        else
            out.push_back(key);
    }
}

/// Refuse input that reaches undefined behaviour in toml++ 3.3 (Debian 12's version) before it
/// is parsed. Its is_non_ascii_horizontal_whitespace() reaches TOML_UNREACHABLE for most code
/// points from U+00A1 (marzer/tomlplusplus issues 190 and 295, fixed upstream in PR 305); the
/// parser asks it about every character where whitespace may occur. In valid TOML non-ASCII
/// text appears only in strings and comments, and the parser asks inside a string only after a
/// backslash in a multi-line basic string ("""...\). A small lexer finds those places; returns
/// the line of the first hazard, or 0 if none.
std::size_t findTomlppHazard(std::string_view t) {
    enum class State { Normal, Comment, Basic, Literal, MultiBasic, MultiLiteral };
    State st = State::Normal;
    std::size_t line = 1;
    const auto nonAscii = [](char c) { return static_cast<unsigned char>(c) >= 0x80; };
    const auto at = [&t](std::size_t i, std::string_view s) { return t.substr(i, s.size()) == s; };
    const std::size_t start = t.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a UTF-8 byte-order mark is allowed
    for (std::size_t i = start; i < t.size(); ++i) {
        const char c = t[i];
        if (c == '\n') ++line;
        switch (st) {
            case State::Normal:
                if (nonAscii(c)) return line;
                if (c == '#') st = State::Comment;
                else if (at(i, "\"\"\"")) { st = State::MultiBasic; i += 2; }
                else if (at(i, "'''")) { st = State::MultiLiteral; i += 2; }
                else if (c == '"') st = State::Basic;
                else if (c == '\'') st = State::Literal;
                break;
            case State::Comment:
                if (c == '\n') st = State::Normal;
                break;
            case State::Basic:
                if (c == '\\') { if (i + 1 < t.size() && t[i + 1] != '\n') ++i; }
                else if (c == '"' || c == '\n') st = State::Normal;
                break;
            case State::Literal:
                if (c == '\'' || c == '\n') st = State::Normal;
                break;
            case State::MultiBasic:
                if (c == '\\') {
                    ++i;
                    if (i >= t.size()) break;
                    if (nonAscii(t[i])) return line;
                    if (t[i] == ' ' || t[i] == '\t' || t[i] == '\r' || t[i] == '\n') {
                        // Line-ending backslash: the parser skips whitespace and line breaks.
                        while (i < t.size() && (t[i] == ' ' || t[i] == '\t' || t[i] == '\r' || t[i] == '\n')) {
                            if (t[i] == '\n') ++line;
                            ++i;
                        }
                        if (i < t.size() && nonAscii(t[i])) return line;
                        --i;  // the loop's ++i visits t[i] next
                    }
                } else if (at(i, "\"\"\"")) {
                    i += 2;
                    for (int extra = 0; extra < 2 && i + 1 < t.size() && t[i + 1] == '"'; ++extra) ++i;
                    st = State::Normal;
                }
                break;
            case State::MultiLiteral:
                if (at(i, "'''")) {
                    i += 2;
                    for (int extra = 0; extra < 2 && i + 1 < t.size() && t[i + 1] == '\''; ++extra) ++i;
                    st = State::Normal;
                }
                break;
        }
    }
    return 0;
}

}  // namespace

std::string Bounds::describe() const {
    const bool hasMin = std::isfinite(min), hasMax = std::isfinite(max);
    std::string s = "a finite number";
    if (hasMin && hasMax)
        s = "a number in " + std::string(minExclusive ? "(" : "[") + formatReal(min) + ", " +
            formatReal(max) + (maxExclusive ? ")" : "]");
    else if (hasMin)
        s = "a number " + std::string(minExclusive ? "> " : ">= ") + formatReal(min);
    else if (hasMax)
        s = "a number " + std::string(maxExclusive ? "< " : "<= ") + formatReal(max);
    return s;
}

bool Bounds::contains(Real v) const {
    if (!std::isfinite(v)) return false;
    if (minExclusive ? !(v > min) : !(v >= min)) return false;
    if (maxExclusive ? !(v < max) : !(v <= max)) return false;
    return true;
}

struct Config::Impl {
    std::string source;
    std::filesystem::path baseDir;  ///< where relative file names in the case point from
    toml::table input;
    toml::table resolved;
    std::set<std::string> used;

    const toml::node* find(std::string_view key) const {
        return input.at_path(key).node();
    }
    [[noreturn]] void fail(std::string_view key, const std::string& value, std::string_view msg) const {
        std::string s = oneLine(source) + ": " + oneLine(key);
        if (!value.empty()) s += " = " + value;
        s += ": " + std::string(msg);
        throw UserError(s);
    }
    template <class T>
    void record(std::string_view key, T value) {
        used.insert(std::string(key));
        // Insert into nested tables of `resolved` ("name[i]" segments: the i-th of an array of
        // tables).
        toml::table* t = &resolved;
        std::string k(key);
        std::size_t pos;
        while ((pos = k.find('.')) != std::string::npos) {
            std::string head;
            long long index = -1;
            splitSegment(k.substr(0, pos), head, index);
            auto it = t->find(head);
            if (index < 0) {
                if (it == t->end() || !it->second.is_table()) t->insert_or_assign(head, toml::table{});
                t = (*t)[head].as_table();
            } else {
                if (it == t->end() || !it->second.is_array()) t->insert_or_assign(head, toml::array{});
                auto* arr = (*t)[head].as_array();
                while (arr->size() <= static_cast<std::size_t>(index)) arr->push_back(toml::table{});
                if (!arr->get(static_cast<std::size_t>(index))->is_table())
                    arr->replace(arr->begin() + index, toml::table{});
                t = arr->get(static_cast<std::size_t>(index))->as_table();
            }
            k = k.substr(pos + 1);
        }
        t->insert_or_assign(k, value);
    }
};

Config::Config(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Config::Config(Config&&) noexcept = default;
Config& Config::operator=(Config&&) noexcept = default;
Config::~Config() = default;

Config Config::fromString(std::string_view text, std::string sourceName) {
    auto impl = std::make_unique<Impl>();
    impl->source = std::move(sourceName);
    if (const std::size_t line = findTomlppHazard(text))
        throw UserError(oneLine(impl->source) + ":" + std::to_string(line) +
                        ": invalid TOML: non-ASCII character outside a string or comment (or right after a "
                        "backslash in a \"\"\" string)");
    try {
        impl->input = toml::parse(text, impl->source);
    } catch (const toml::parse_error& e) {
        std::ostringstream os;
        os << oneLine(impl->source) << ":" << e.source().begin.line << ": invalid TOML: " << oneLine(e.description());
        throw UserError(os.str());
    }
    return Config(std::move(impl));
}

Config Config::fromFile(const std::filesystem::path& file) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw UserError(oneLine(file.string()) + ": is a directory, expected a case file (TOML)");
    std::ifstream in(file, std::ios::binary);
    if (!in) throw UserError(oneLine(file.string()) + ": cannot open case file (missing or unreadable)");
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    if (text.find('\0') != std::string::npos)
        throw UserError(oneLine(file.string()) + ": invalid TOML: file contains a NUL byte");
    Config c = fromString(text, file.string());
    c.impl_->baseDir = std::filesystem::absolute(file, ec).parent_path();
    return c;
}

void Config::applyOverride(std::string_view assignment) {
    const std::string shown = "--set " + oneLine(assignment, 120);
    const auto eq = assignment.find('=');
    if (eq == std::string_view::npos || eq == 0) throw UserError(shown + ": expected section.key=value");
    std::string key(assignment.substr(0, eq));
    std::string value(assignment.substr(eq + 1));
    key.erase(std::remove_if(key.begin(), key.end(), [](unsigned char c) { return std::isspace(c); }),
              key.end());
    if (key.find('.') == std::string::npos) throw UserError(shown + ": expected section.key=value");
    // Every segment must be a bare key, or name[i] before the last: "a..b", ".a" or "a."
    // address nothing a getter reads.
    for (std::size_t start = 0;;) {
        const std::size_t dot = key.find('.', start);
        const std::string seg = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        std::string name;
        long long index = -1;
        if (!splitSegment(seg, name, index) || (dot == std::string::npos && index >= 0))
            throw UserError(shown + ": expected section.key=value with keys of letters, digits, _ and -");
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    if (std::any_of(value.begin(), value.end(), [](unsigned char c) { return c < 0x20 && c != '\t'; }))
        throw UserError(shown + ": the value must not contain control characters");
    toml::table parsed;
    try {
        parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
        // A bare word: take it as a string, without the spaces around it.
        const auto first = value.find_first_not_of(" \t");
        const auto last = value.find_last_not_of(" \t");
        parsed = toml::table{};
        parsed.insert("v", first == std::string::npos ? std::string() : value.substr(first, last - first + 1));
    }
    toml::table* t = &impl_->input;
    std::string k = key;
    std::size_t pos;
    while ((pos = k.find('.')) != std::string::npos) {
        std::string head;
        long long index = -1;
        splitSegment(k.substr(0, pos), head, index);
        auto it = t->find(head);
        if (index >= 0) {
            // An existing [[head]] table: overrides change a case, they do not add walls.
            const toml::array* arr = it == t->end() ? nullptr : it->second.as_array();
            if (!arr || static_cast<std::size_t>(index) >= arr->size() || !arr->get(static_cast<std::size_t>(index))->is_table())
                throw UserError(shown + ": " + k.substr(0, pos) + " is not one of the case's [[" + head + "]] tables");
            t = (*t)[head].as_array()->get(static_cast<std::size_t>(index))->as_table();
        } else {
            if (it == t->end()) t->insert_or_assign(head, toml::table{});
            else if (!it->second.is_table())
                throw UserError(shown + ": " + head + " is not a table");
            t = (*t)[head].as_table();
        }
        k = k.substr(pos + 1);
    }
    t->insert_or_assign(k, *parsed["v"].node());
}

bool Config::has(std::string_view key) const { return impl_->find(key) != nullptr; }

Real Config::real(std::string_view key, Real def, Bounds bounds) {
    const toml::node* n = impl_->find(key);
    Real v = def;
    if (n) {
        if (n->is_floating_point()) v = *n->value<double>();
        else if (n->is_integer()) v = static_cast<Real>(*n->value<std::int64_t>());
        else impl_->fail(key, nodeText(*n), "expected " + bounds.describe() + ", got " + nodeType(*n));
    }
    if (!bounds.contains(v)) impl_->fail(key, formatReal(v), "expected " + bounds.describe());
    impl_->record(key, v);
    return v;
}

Real Config::requiredReal(std::string_view key, Bounds bounds) {
    if (!impl_->find(key)) impl_->fail(key, "", "missing; expected " + bounds.describe());
    return real(key, 0.0, bounds);
}

std::optional<Real> Config::realOrAuto(std::string_view key, std::optional<Real> def, Bounds bounds) {
    const toml::node* n = impl_->find(key);
    if (!n) {
        if (!def) { impl_->record(key, std::string("auto")); return std::nullopt; }
        return real(key, *def, bounds);
    }
    if (n->is_string()) {
        if (*n->value<std::string>() == "auto") { impl_->record(key, std::string("auto")); return std::nullopt; }
        impl_->fail(key, nodeText(*n), "expected \"auto\" or " + bounds.describe());
    }
    if (!n->is_number())
        impl_->fail(key, nodeText(*n), "expected \"auto\" or " + bounds.describe() + ", got " + nodeType(*n));
    return real(key, 0.0, bounds);
}

long long Config::integer(std::string_view key, long long def, long long min, long long max) {
    const toml::node* n = impl_->find(key);
    long long v = def;
    const std::string want = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    if (n) {
        if (n->is_integer()) v = *n->value<std::int64_t>();
        else if (n->is_floating_point()) {
            const double d = *n->value<double>();
            if (!std::isfinite(d) || d != std::floor(d) || std::fabs(d) > 9e15)
                impl_->fail(key, nodeText(*n), "expected " + want);
            v = static_cast<long long>(d);
        } else impl_->fail(key, nodeText(*n), "expected " + want + ", got " + nodeType(*n));
    }
    if (v < min || v > max) impl_->fail(key, std::to_string(v), "expected " + want);
    impl_->record(key, static_cast<std::int64_t>(v));
    return v;
}

bool Config::boolean(std::string_view key, bool def) {
    const toml::node* n = impl_->find(key);
    bool v = def;
    if (n) {
        if (!n->is_boolean()) impl_->fail(key, nodeText(*n), "expected true or false, got " + nodeType(*n));
        v = *n->value<bool>();
    }
    impl_->record(key, v);
    return v;
}

namespace {
std::string joinQuoted(const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i] + "\"";
    return s;
}
}  // namespace

std::string Config::string(std::string_view key, std::string def, const std::vector<std::string>& allowed) {
    const toml::node* n = impl_->find(key);
    std::string v = std::move(def);
    if (n) {
        if (!n->is_string()) impl_->fail(key, nodeText(*n), "expected a string, got " + nodeType(*n));
        v = *n->value<std::string>();
    }
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end())
        impl_->fail(key, oneLine('"' + v + '"', kMaxValueText), "expected one of " + joinQuoted(allowed));
    impl_->record(key, v);
    return v;
}

std::vector<std::string> Config::stringList(std::string_view key, std::vector<std::string> def,
                                            const std::vector<std::string>& allowed) {
    const toml::node* n = impl_->find(key);
    std::vector<std::string> v = std::move(def);
    if (n) {
        const auto* arr = n->as_array();
        if (!arr) impl_->fail(key, nodeText(*n), "expected an array of strings, got " + nodeType(*n));
        v.clear();
        for (const auto& e : *arr) {
            if (!e.is_string()) impl_->fail(key, nodeText(*n), "expected an array of strings");
            v.push_back(*e.value<std::string>());
        }
    }
    for (const auto& s : v)
        if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end())
            impl_->fail(key, oneLine('"' + s + '"', kMaxValueText), "expected each of " + joinQuoted(allowed));
    toml::array out;
    for (const auto& s : v) out.push_back(s);
    impl_->record(key, out);
    return v;
}

Vec2 Config::requiredVec2(std::string_view key, Bounds bounds) {
    const toml::node* n = impl_->find(key);
    const std::string want = "an array of two numbers [x, y], each " + bounds.describe();
    if (!n) impl_->fail(key, "", "missing; expected " + want);
    const auto* arr = n->as_array();
    if (!arr || arr->size() != 2 || !(*arr)[0].is_number() || !(*arr)[1].is_number())
        impl_->fail(key, nodeText(*n), "expected " + want);
    auto num = [](const toml::node& e) {
        return e.is_integer() ? static_cast<Real>(*e.value<std::int64_t>()) : *e.value<double>();
    };
    const Vec2 v{num((*arr)[0]), num((*arr)[1])};
    if (!bounds.contains(v.x) || !bounds.contains(v.y)) impl_->fail(key, nodeText(*n), "expected " + want);
    toml::array out;
    out.push_back(v.x);
    out.push_back(v.y);
    impl_->record(key, out);
    return v;
}

std::filesystem::path Config::requiredPath(std::string_view key) {
    const toml::node* n = impl_->find(key);
    if (!n) impl_->fail(key, "", "missing; expected a file name (a string)");
    if (!n->is_string() || n->value<std::string>()->empty())
        impl_->fail(key, nodeText(*n), "expected a file name (a non-empty string), got " + nodeType(*n));
    std::filesystem::path p(*n->value<std::string>());
    std::error_code ec;
    if (p.is_relative()) p = impl_->baseDir.empty() ? std::filesystem::absolute(p, ec) : impl_->baseDir / p;
    p = p.lexically_normal();
    impl_->record(key, p.string());
    return p;
}

std::size_t Config::tableCount(std::string_view key) {
    const toml::node* n = impl_->find(key);
    if (!n) return 0;
    const auto* arr = n->as_array();
    if (arr && arr->empty()) {
        impl_->used.insert(std::string(key));
        return 0;
    }
    if (!arr || !arr->is_array_of_tables())
        impl_->fail(key, nodeText(*n), "expected [[" + std::string(key) + "]] tables, got " + nodeType(*n));
    return arr->size();
}

void Config::finish() const {
    std::vector<std::string> leaves;
    collectLeaves(impl_->input, "", leaves);
    for (const auto& k : leaves) {
        if (impl_->used.count(k)) continue;
        // An empty section is fine when the run read keys in it (all of them defaulted).
        const auto under = impl_->used.lower_bound(k + ".");
        if (under != impl_->used.end() && under->rfind(k + ".", 0) == 0) continue;
        std::string best;
        std::size_t bestD = 4;
        for (const auto& u : impl_->used) {
            const std::size_t d = editDistance(k, u);
            if (d < bestD) { bestD = d; best = u; }
        }
        std::string msg = "unknown key";
        if (!best.empty()) msg += " (did you mean '" + best + "'?)";
        const toml::node* n = impl_->find(k);
        impl_->fail(k, n ? nodeText(*n) : "", msg);
    }
}

std::string Config::resolvedToml() const {
    std::ostringstream os;
    os << "# Resolved configuration: every key the run used, defaults filled in (SI units).\n"
       << "# Source: " << impl_->source << "\n\n"
       << impl_->resolved << "\n";
    return os.str();
}

const std::string& Config::source() const { return impl_->source; }

void Config::fail(std::string_view key, std::string_view message) const {
    const toml::node* n = impl_->find(key);
    impl_->fail(key, n ? nodeText(*n) : "", message);
}

}  // namespace rbcsph::io
