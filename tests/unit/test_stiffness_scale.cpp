/// membrane.stiffness_scale: the preset's Kl, Kb and Ks times the scale (a stiffer or softer
/// cell), the rest of the membrane unchanged; a scale <= 0 is bad input.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "scenario/case.hpp"

namespace rbcsph::scenario {
namespace {

const std::string kShear = std::string(RBCSPH_SOURCE_DIR) + "/cases/shear.toml";

TEST(StiffnessScale, ScalesTheThreeConstants) {
    const auto one = Case::fromFile(kShear).spec().cells->cells.at(0);
    const auto ten = Case::fromFile(kShear, {"membrane.stiffness_scale=10"}).spec().cells->cells.at(0);
    EXPECT_DOUBLE_EQ(one.stiffnessScale, 1.0);
    EXPECT_DOUBLE_EQ(ten.params.kl, 10 * one.params.kl);
    EXPECT_DOUBLE_EQ(ten.params.kb, 10 * one.params.kb);
    EXPECT_DOUBLE_EQ(ten.params.ks, 10 * one.params.ks);
    EXPECT_DOUBLE_EQ(ten.params.l0, one.params.l0);
    EXPECT_DOUBLE_EQ(ten.params.se, one.params.se);
}

TEST(StiffnessScale, MustBePositive) {
    try {
        (void)Case::fromFile(kShear, {"membrane.stiffness_scale=0"});
        ADD_FAILURE() << "stiffness_scale = 0 accepted";
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("membrane.stiffness_scale"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace rbcsph::scenario
