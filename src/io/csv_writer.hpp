#pragma once
/// \file CSV time series with a header of names and units: "time [s],kinetic_energy [J/m],...".
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace rbcsph::io {

struct CsvColumn {
    std::string name;  ///< snake_case
    std::string unit;  ///< SI, "1" for dimensionless
};

class CsvWriter {
public:
    /// Creates (truncates) the file and writes the header line `name [unit],...`.
    CsvWriter(const std::filesystem::path& file, std::vector<CsvColumn> columns);
    /// Resume: keep the existing file's header (which must match) and the rows whose first
    /// value is <= resumeTime, drop the rest, and append after them. UserError if the file is
    /// missing or its header differs.
    CsvWriter(const std::filesystem::path& file, std::vector<CsvColumn> columns, Real resumeTime);
    /// Append one row; size must equal the number of columns (CHECKed). Written with 17
    /// significant digits so that values round-trip exactly.
    void row(const std::vector<Real>& values);
    void flush();
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
    std::vector<CsvColumn> columns_;
    std::ofstream out_;
};

}  // namespace rbcsph::io
