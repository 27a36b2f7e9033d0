#include "io/csv_writer.hpp"

#include <cstdio>
#include <cstdlib>

#include "io/json_writer.hpp"

#include "core/error.hpp"

namespace rbcsph::io {

CsvWriter::CsvWriter(const std::filesystem::path& file, std::vector<CsvColumn> columns)
    : path_(file), columns_(std::move(columns)), out_(file, std::ios::trunc) {
    if (!out_) throw UserError(file.string() + ": cannot create file");
    for (std::size_t i = 0; i < columns_.size(); ++i)
        out_ << (i ? "," : "") << columns_[i].name << " [" << columns_[i].unit << "]";
    out_ << '\n';
}

namespace {
std::string headerLine(const std::vector<CsvColumn>& columns) {
    std::string h;
    for (std::size_t i = 0; i < columns.size(); ++i) h += (i ? "," : "") + columns[i].name + " [" + columns[i].unit + "]";
    return h;
}
}  // namespace

CsvWriter::CsvWriter(const std::filesystem::path& file, std::vector<CsvColumn> columns, Real resumeTime)
    : path_(file), columns_(std::move(columns)) {
    std::ifstream in(file);
    if (!in) throw UserError(file.string() + ": missing; cannot resume its time series");
    std::string line, kept;
    std::getline(in, line);
    if (line != headerLine(columns_))
        throw UserError(file.string() + ": header differs from this version's; cannot resume");
    kept = line + '\n';
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const Real t = std::strtod(line.c_str(), nullptr);
        if (t <= resumeTime) kept += line + '\n';
    }
    in.close();
    writeFileAtomic(file, kept);
    out_.open(file, std::ios::app);
    if (!out_) throw UserError(file.string() + ": cannot append");
}

void CsvWriter::row(const std::vector<Real>& values) {
    RBCSPH_CHECK_EQ(values.size(), columns_.size());
    char buf[32];
    for (std::size_t i = 0; i < values.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%.17g", values[i]);
        if (i) out_ << ',';
        out_ << buf;
    }
    out_ << '\n';
}

void CsvWriter::flush() { out_.flush(); }

}  // namespace rbcsph::io
