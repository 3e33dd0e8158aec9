#include "tag_amcl/tags/tag_solver_params.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/validation_cases.h"

namespace tag_amcl {
namespace {

TEST(TagSolverParamsTest, DefaultsAreValid) {
  EXPECT_TRUE(ValidateTagSolverParams(TagSolverParams()).empty());
}

TEST(TagSolverParamsTest, NoiseModelQuadraticInRangeWithIncidenceFactor) {
  TagSolverParams p;
  p.position_sigma_base = 0.001;
  p.position_sigma_per_m = 0.002;
  p.position_sigma_per_m2 = 0.003;
  p.position_sigma_incidence_gain = 0.5;
  EXPECT_DOUBLE_EQ(p.positionSigma(0.0), 0.001);
  EXPECT_DOUBLE_EQ(p.positionSigma(2.0), 0.001 + 0.004 + 0.012);
  // 60 deg: 1 + 0.5 (1 - 0.5) = 1.25; the sign of the incidence does not matter.
  EXPECT_NEAR(p.positionSigma(2.0, M_PI / 3), 0.017 * 1.25, 1e-15);
  EXPECT_NEAR(p.positionSigma(2.0, -M_PI / 3), 0.017 * 1.25, 1e-15);
  EXPECT_DOUBLE_EQ(p.positionSigma(2.0, 0.0), p.positionSigma(2.0));
}

// The fitted defaults (docs/tags.md): 2.9 mm at 1 m, 25 mm at 3 m, 70 mm at
// 5 m head-on, about half at 60 deg, positive at grazing incidence.
TEST(TagSolverParamsTest, FittedDefaults) {
  const TagSolverParams p;
  // 0.00005 + 0.0019 r^2, times 1 + 0.5 (1 - cos theta) (docs/tags.md).
  EXPECT_NEAR(p.positionSigma(1.0), 0.00195, 0.00001);
  EXPECT_NEAR(p.positionSigma(3.0), 0.01715, 0.00002);
  EXPECT_NEAR(p.positionSigma(5.0), 0.04755, 0.00005);
  EXPECT_NEAR(p.positionSigma(5.0, M_PI / 3), 0.04755 * 1.25, 0.00005);
  EXPECT_GT(p.positionSigma(3.0, 1.0), p.positionSigma(3.0));  // an oblique tag is worse placed
  EXPECT_GT(p.positionSigma(3.0, M_PI / 2), 0.0);
}

TEST(TagSolverParamsTest, MessagesNameFieldValueAndRule) {
  TagSolverParams p;
  p.position_sigma_base = 0.0;
  p.max_range = NAN;
  p.ransac_max_iterations = 0;
  const auto errors = ValidateTagSolverParams(p);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectErrorsAre(errors, {"tags.position_sigma_base (0) must be > 0",
                                                              "tags.max_range (nan) must be > 0",
                                                              "tags.ransac_max_iterations (0) must be >= 1"}));

  TagSolverParams q;
  q.position_sigma_per_m2 = -0.001;
  q.position_sigma_incidence_gain = -1.0;
  const auto more = ValidateTagSolverParams(q);
  ASSERT_EQ(more.size(), 2u);
  EXPECT_EQ(more[0], "tags.position_sigma_per_m2 (-0.001) must be >= 0");
  EXPECT_EQ(more[1], "tags.position_sigma_incidence_gain (-1) must be > -1");
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
