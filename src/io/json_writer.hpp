#pragma once
/// \file A small ordered JSON object builder for summary.json and run.json.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "core/types.hpp"

namespace rbcsph::io {

class Json {
public:
    Json() = default;  ///< an empty object
    Json& set(const std::string& key, Real value);
    Json& set(const std::string& key, long long value);
    Json& set(const std::string& key, int value) { return set(key, static_cast<long long>(value)); }
    Json& set(const std::string& key, bool value);
    Json& set(const std::string& key, const std::string& value);
    Json& set(const std::string& key, const char* value) { return set(key, std::string(value)); }
    Json& set(const std::string& key, const std::vector<Real>& values);
    Json& set(const std::string& key, Json object);
    /// An array of objects (e.g. one per cell).
    Json& set(const std::string& key, std::vector<Json> objects);
    /// Serialise (pretty-printed, keys in insertion order). Non-finite numbers become null.
    std::string dump(int indent = 0) const;
    /// Write atomically (temporary file + rename).
    void write(const std::filesystem::path& file) const;

private:
    using Value = std::variant<Real, long long, bool, std::string, std::vector<Real>,
                               std::shared_ptr<Json>, std::shared_ptr<std::vector<Json>>>;
    std::vector<std::pair<std::string, Value>> items_;
};

/// Write text to a file atomically: FILE.tmp, fsync, rename. Throws UserError on failure.
void writeFileAtomic(const std::filesystem::path& file, const std::string& text);

}  // namespace rbcsph::io
