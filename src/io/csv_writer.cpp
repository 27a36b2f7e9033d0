#include "io/csv_writer.hpp"

#include <cstdio>

#include "core/error.hpp"

namespace rbcsph::io {

CsvWriter::CsvWriter(const std::filesystem::path& file, std::vector<CsvColumn> columns)
    : path_(file), columns_(std::move(columns)), out_(file, std::ios::trunc) {
    if (!out_) throw UserError(file.string() + ": cannot create file");
    for (std::size_t i = 0; i < columns_.size(); ++i)
        out_ << (i ? "," : "") << columns_[i].name << " [" << columns_[i].unit << "]";
    out_ << '\n';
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
