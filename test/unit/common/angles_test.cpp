// Tests include/tag_amcl/common/angles.h.
#include "tag_amcl/common/angles.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tag_amcl {
namespace {

TEST(NormalizeAngle, KeepsAnglesAlreadyInRange) {
  EXPECT_DOUBLE_EQ(NormalizeAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(NormalizeAngle(1.0), 1.0);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-3.0), -3.0);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-M_PI), -M_PI);
}

TEST(NormalizeAngle, PiMapsToMinusPi) {
  // The range is half-open [-pi, pi): +pi and its odd multiples become -pi.
  EXPECT_DOUBLE_EQ(NormalizeAngle(M_PI), -M_PI);
  EXPECT_DOUBLE_EQ(NormalizeAngle(3.0 * M_PI), -M_PI);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-3.0 * M_PI), -M_PI);
}

TEST(NormalizeAngle, WrapsByWholeTurns) {
  EXPECT_NEAR(NormalizeAngle(7.0), 7.0 - 2.0 * M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-7.0), -7.0 + 2.0 * M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(2.0 * M_PI), 0.0, 1e-12);
  EXPECT_NEAR(NormalizeAngle(0.5 + 20.0 * M_PI), 0.5, 1e-11);
  EXPECT_NEAR(NormalizeAngle(-0.5 - 20.0 * M_PI), -0.5, 1e-11);
}

TEST(NormalizeAngle, ResultIsAlwaysInHalfOpenRange) {
  for (int k = -2000; k <= 2000; ++k) {
    const double a = k * 0.01 * M_PI;
    const double r = NormalizeAngle(a);
    EXPECT_GE(r, -M_PI) << "input " << a;
    EXPECT_LT(r, M_PI) << "input " << a;
    EXPECT_NEAR(std::cos(r), std::cos(a), 1e-9);
    EXPECT_NEAR(std::sin(r), std::sin(a), 1e-9);
  }
}

// Known edge case: the largest double below -pi. fmod(a + pi, 2pi) is
// -4.4e-16; adding 2pi rounds back to exactly 2pi, so the function returns
// +pi, outside its documented range [-pi, pi).
TEST(NormalizeAngle, JustBelowMinusPiStaysInRange) {
  const double a = std::nextafter(-M_PI, -10.0);
  const double r = NormalizeAngle(a);
  EXPECT_GE(r, -M_PI);
  EXPECT_LT(r, M_PI) << "NormalizeAngle(" << a << ") returned " << r;
}

TEST(AngleDiff, SmallestSignedDifference) {
  EXPECT_NEAR(AngleDiff(0.3, 0.1), 0.2, 1e-12);
  EXPECT_NEAR(AngleDiff(0.1, 0.3), -0.2, 1e-12);
}

TEST(AngleDiff, AcrossThePiSeam) {
  // 179 deg vs -179 deg are 2 deg apart, not 358.
  const double a = M_PI - 0.1, b = -M_PI + 0.1;
  EXPECT_NEAR(AngleDiff(a, b), -0.2, 1e-12);
  EXPECT_NEAR(AngleDiff(b, a), 0.2, 1e-12);
  EXPECT_NEAR(AngleDiff(M_PI, -M_PI), 0.0, 1e-12);
  // Half a turn apart: the half-open range gives -pi.
  EXPECT_DOUBLE_EQ(AngleDiff(M_PI / 2, -M_PI / 2), -M_PI);
}

// ParseAngle: the one "deg" reader of the scenario loader, the tag map and
// tag_amcl_sensor_mounts.
TEST(ParseAngle, ReadsRadiansAndDegrees) {
  double a = 0.0;
  ASSERT_TRUE(ParseAngle("1.5", &a));
  EXPECT_EQ(a, 1.5);
  ASSERT_TRUE(ParseAngle("90deg", &a));
  EXPECT_EQ(a, 90.0 * M_PI / 180.0);
  ASSERT_TRUE(ParseAngle("-90deg", &a));
  EXPECT_EQ(a, -M_PI / 2);
  ASSERT_TRUE(ParseAngle("-45.5deg", &a));
  EXPECT_EQ(a, -45.5 * M_PI / 180.0);
  ASSERT_TRUE(ParseAngle("1e2deg", &a));
  EXPECT_EQ(a, 100.0 * M_PI / 180.0);
  // Spaces around the number, as the scenario loader always took them.
  ASSERT_TRUE(ParseAngle(" 180 deg", &a));
  EXPECT_EQ(a, M_PI);
  ASSERT_TRUE(ParseAngle("0.25 ", &a));
  EXPECT_EQ(a, 0.25);
}

TEST(ParseAngle, RefusesWhatIsNotOneNumber) {
  for (const char* bad : {"", " ", "deg", "north", "90 degrees", "90deg ", "90rad", "1.5x", "90degdeg", "deg90",
                          "1,5"}) {
    double a = 7.0;
    EXPECT_FALSE(ParseAngle(bad, &a)) << bad;
    EXPECT_EQ(a, 7.0) << bad;
  }
}

TEST(ParseAngle, LeavesNonFiniteValuesToTheCaller) {
  double a = 0.0;
  ASSERT_TRUE(ParseAngle("inf", &a));
  EXPECT_TRUE(std::isinf(a));
  ASSERT_TRUE(ParseAngle("nandeg", &a));
  EXPECT_TRUE(std::isnan(a));
}

TEST(ParseDegrees, NeedsTheSuffix) {
  double a = 0.0;
  EXPECT_FALSE(ParseDegrees("1.5", &a));
  EXPECT_FALSE(ParseDegrees("north", &a));
  ASSERT_TRUE(ParseDegrees("36deg", &a));
  EXPECT_EQ(a, 36.0 * M_PI / 180.0);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
