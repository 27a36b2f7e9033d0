#pragma once
/// \file A list of 2D points from a CSV file, one "x,y" (m) per line: a membrane's shape.csv
/// (membrane::loadShape) or a wall's outline ([[wall]] shape = "polygon").
#include <filesystem>
#include <vector>

#include "core/types.hpp"

namespace rbcsph {

enum class HeaderLine {
    Always,   ///< the first line is a header, whatever it holds (shape.csv from `rbcsph relax`)
    Allowed,  ///< the first line is a header if it is not two numbers
};

/// The points of `file` in order; blank lines are skipped. Throws UserError naming the file (and
/// the line) when it cannot be opened or a line is not two finite numbers "x,y". `what` names
/// the file's role in the message ("shape file", "outline file").
std::vector<Vec2> readPointFile(const std::filesystem::path& file, HeaderLine header, const char* what);

}  // namespace rbcsph
