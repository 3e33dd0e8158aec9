#include "tag_amcl/tags/tag_solver_params.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tag_amcl {
namespace {

TEST(TagSolverParamsTest, DefaultsAreValid) {
  EXPECT_TRUE(ValidateTagSolverParams(TagSolverParams()).empty());
}

TEST(TagSolverParamsTest, NoiseModelIsAffineInRange) {
  const TagSolverParams p;
  EXPECT_DOUBLE_EQ(p.positionSigma(0.0), 0.01);
  EXPECT_DOUBLE_EQ(p.positionSigma(4.0), 0.01 + 0.005 * 4.0);
}

TEST(TagSolverParamsTest, MessagesNameFieldValueAndRule) {
  TagSolverParams p;
  p.position_sigma_base = 0.0;
  p.max_range = NAN;
  p.ransac_max_iterations = 0;
  const auto errors = ValidateTagSolverParams(p);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0], "tags.position_sigma_base (0) must be > 0");
  EXPECT_EQ(errors[1], "tags.max_range (nan) must be > 0");
  EXPECT_EQ(errors[2], "tags.ransac_max_iterations (0) must be >= 1");
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
