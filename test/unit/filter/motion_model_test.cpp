// Tests include/tag_amcl/filter/motion_model.h: names, validation, factory.
#include "tag_amcl/filter/motion_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tag_amcl/filter/differential_motion_model.h"
#include "tag_amcl/filter/omni_motion_model.h"

namespace tag_amcl {
namespace {

TEST(ParseMotionModelType, AmclNames) {
  MotionModelType t = MotionModelType::kDiff;
  ASSERT_TRUE(ParseMotionModelType("omni-corrected", &t));
  EXPECT_EQ(t, MotionModelType::kOmniCorrected);
  ASSERT_TRUE(ParseMotionModelType("diff", &t));
  EXPECT_EQ(t, MotionModelType::kDiff);
  ASSERT_TRUE(ParseMotionModelType("omni", &t));
  EXPECT_EQ(t, MotionModelType::kOmni);
  ASSERT_TRUE(ParseMotionModelType("diff-corrected", &t));
  EXPECT_EQ(t, MotionModelType::kDiffCorrected);
}

TEST(ParseMotionModelType, UnknownNameLeavesTypeAlone) {
  MotionModelType t = MotionModelType::kOmni;
  EXPECT_FALSE(ParseMotionModelType("tank", &t));
  EXPECT_FALSE(ParseMotionModelType("Diff", &t));
  EXPECT_FALSE(ParseMotionModelType("", &t));
  EXPECT_EQ(t, MotionModelType::kOmni);
}

TEST(MotionModelType, ToStringRoundTrips) {
  for (MotionModelType t : {MotionModelType::kDiff, MotionModelType::kOmni,
                            MotionModelType::kDiffCorrected, MotionModelType::kOmniCorrected}) {
    MotionModelType parsed = t == MotionModelType::kDiff ? MotionModelType::kOmni : MotionModelType::kDiff;
    ASSERT_TRUE(ParseMotionModelType(ToString(t), &parsed)) << ToString(t);
    EXPECT_EQ(parsed, t);
  }
}

TEST(ValidateMotionModelParams, DefaultsAreValid) {
  EXPECT_TRUE(ValidateMotionModelParams(MotionModelParams()).empty());
}

TEST(ValidateMotionModelParams, NamesTheBadAlpha) {
  MotionModelParams p;
  p.alpha3 = -0.1;
  p.alpha5 = std::nan("");
  const auto errors = ValidateMotionModelParams(p);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("odom_alpha3"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("-0.1"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("odom_alpha5"), std::string::npos) << errors[1];
}

TEST(CreateMotionModel, MakesTheRequestedKind) {
  MotionModelParams p;
  p.type = MotionModelType::kDiff;
  auto diff = CreateMotionModel(p);
  EXPECT_NE(dynamic_cast<DifferentialMotionModel*>(diff.get()), nullptr);
  p.type = MotionModelType::kDiffCorrected;
  EXPECT_NE(dynamic_cast<DifferentialMotionModel*>(CreateMotionModel(p).get()), nullptr);
  p.type = MotionModelType::kOmni;
  EXPECT_NE(dynamic_cast<OmniMotionModel*>(CreateMotionModel(p).get()), nullptr);
  p.type = MotionModelType::kOmniCorrected;
  EXPECT_NE(dynamic_cast<OmniMotionModel*>(CreateMotionModel(p).get()), nullptr);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
