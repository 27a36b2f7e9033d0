#include "core/point_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace rbcsph {

namespace {
/// Two finite numbers "x,y" (or "x y") and nothing else.
bool parsePoint(std::string line, Vec2& r) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    std::string rest;
    return (ls >> r.x >> r.y) && !(ls >> rest) && std::isfinite(r.x) && std::isfinite(r.y);
}
}  // namespace

std::vector<Vec2> readPointFile(const std::filesystem::path& file, HeaderLine header, const char* what) {
    std::error_code ec;
    std::ifstream in(file);
    if (!in || std::filesystem::is_directory(file, ec)) throw UserError(file.string() + ": cannot open " + what);
    std::string line;
    std::vector<Vec2> points;
    int lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        Vec2 r;
        const bool ok = parsePoint(line, r);
        if (lineNo == 1 && (header == HeaderLine::Always || !ok)) continue;  // "x [m],y [m]"
        if (!ok)
            throw UserError(file.string() + ":" + std::to_string(lineNo) + ": expected two finite numbers 'x,y' (m)");
        points.push_back(r);
    }
    return points;
}

}  // namespace rbcsph
