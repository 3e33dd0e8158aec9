// The simulated S300: beam layout, exact ranges, and the noise the scenario
// asks for (and only that).

#include "tag_amcl/sim/laser_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "sim_test_worlds.h"

namespace tag_amcl {
namespace {

using testing::AnalyticRange;

std::unique_ptr<World> BoxWorld() {
  return std::make_unique<World>(testing::PlainWorldParams(), testing::BoxRoomMap(0.0, 0.0, 8.0, 5.0));
}

TEST(LaserSimulatorTest, S300BeamLayout) {
  const LaserSimParams p;
  EXPECT_EQ(p.beams, 541);
  EXPECT_NEAR(p.angle_min, -135.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(p.angle_increment, 0.5 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.rate, 12.5);
  const auto world = BoxWorld();
  const LaserSimulator laser(p, *world);
  EXPECT_NEAR(laser.angleMax(), 135.0 * M_PI / 180.0, 1e-12);
}

TEST(LaserSimulatorTest, ExactScanMatchesTheBoxWithinAMillimetre) {
  const auto world = BoxWorld();
  LaserSimParams p;
  p.laser_in_base = Pose3{0.12, 0.05, 0.2, 0.0, 0.0, 0.3};  // off-centre and turned
  const LaserSimulator laser(p, *world);
  Rng rng(9);
  std::vector<float> ranges;
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Pose2 base(rng.uniform(0.5, 7.5), rng.uniform(0.5, 4.5), rng.uniform(-M_PI, M_PI));
    laser.scan(base, nullptr, &ranges);
    ASSERT_EQ(ranges.size(), 541u);
    const Pose2 l = base * laser.laserInBase();
    for (int k = 0; k < 541; ++k) {
      const double a = l.yaw + p.angle_min + k * p.angle_increment;
      worst = std::max(worst, std::fabs(ranges[k] - AnalyticRange(l.x, l.y, a, 0.0, 0.0, 8.0, 5.0)));
    }
  }
  EXPECT_LT(worst, 1e-3) << "worst " << worst << " m";
  // float ranges: a few micrometres of rounding at most.
  EXPECT_LT(worst, 1e-5) << "worst " << worst << " m";
}

TEST(LaserSimulatorTest, UpsideDownMountSweepsTheOtherWay) {
  const auto world = BoxWorld();
  LaserSimParams up, down;
  down.laser_in_base.roll = M_PI;
  std::vector<float> a, b;
  const Pose2 base(2.0, 1.5, 0.4);
  LaserSimulator(up, *world).scan(base, nullptr, &a);
  LaserSimulator(down, *world).scan(base, nullptr, &b);
  for (int k = 0; k < 541; ++k) EXPECT_NEAR(a[k], b[540 - k], 1e-5);
}

TEST(LaserSimulatorTest, NoiseClutterAndDropoutsAsConfigured) {
  const auto world = BoxWorld();
  LaserSimParams p;
  p.range_sigma = 0.02;
  p.range_resolution = 0.0;
  p.clutter_probability = 0.05;
  p.dropout_probability = 0.03;
  const LaserSimulator laser(p, *world);
  Rng rng(21);
  std::vector<float> exact, noisy;
  const Pose2 base(4.0, 2.5, 0.2);
  laser.scan(base, nullptr, &exact);
  double sum2 = 0.0;
  int n_gauss = 0, n_short = 0, n_drop = 0, total = 0;
  for (int scan = 0; scan < 200; ++scan) {
    laser.scan(base, &rng, &noisy);
    for (int k = 0; k < 541; ++k, ++total) {
      const double d = noisy[k] - exact[k];
      if (std::isinf(noisy[k])) ++n_drop;
      else if (d < -0.1) ++n_short;
      else {
        sum2 += d * d;
        ++n_gauss;
      }
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n_gauss), 0.02, 0.001);
  EXPECT_NEAR(static_cast<double>(n_drop) / total, 0.03, 0.005);
  // A clutter reading can land within 0.1 m of the truth; nearly all do not.
  EXPECT_NEAR(static_cast<double>(n_short) / total, 0.05 * 0.97, 0.008);
}

TEST(LaserSimulatorTest, QuantisedToCentimetresAndNoReturnValues) {
  const auto world = BoxWorld();
  LaserSimParams p;
  p.clutter_probability = 0.0;
  p.dropout_probability = 0.0;
  Rng rng(2);
  std::vector<float> r;
  LaserSimulator(p, *world).scan(Pose2(4.0, 2.5, 0.0), &rng, &r);
  for (float v : r) EXPECT_NEAR(v * 100.0, std::round(v * 100.0), 1e-3);
  // Out of range: +inf by default (REP 117), range_max or NaN on request.
  p.range_max = 2.0;
  LaserSimulator(p, *world).scan(Pose2(4.0, 2.5, 0.0), nullptr, &r);
  EXPECT_TRUE(std::isinf(r[270]));  // straight ahead, 4 m to the wall
  p.no_return = "max";
  LaserSimulator(p, *world).scan(Pose2(4.0, 2.5, 0.0), nullptr, &r);
  EXPECT_FLOAT_EQ(r[270], 2.0f);
  p.no_return = "nan";
  LaserSimulator(p, *world).scan(Pose2(4.0, 2.5, 0.0), nullptr, &r);
  EXPECT_TRUE(std::isnan(r[270]));
}

TEST(LaserSimulatorTest, SameSeedSameScanOtherSeedOtherNoise) {
  const auto world = BoxWorld();
  const LaserSimulator laser(LaserSimParams(), *world);
  std::vector<float> a, b, c;
  Rng r1(4), r2(4), r3(5);
  laser.scan(Pose2(3.0, 2.0, 1.0), &r1, &a);
  laser.scan(Pose2(3.0, 2.0, 1.0), &r2, &b);
  laser.scan(Pose2(3.0, 2.0, 1.0), &r3, &c);
  EXPECT_EQ(a, b);
  int differ = 0;
  for (size_t k = 0; k < a.size(); ++k) differ += a[k] != c[k];
  EXPECT_GT(differ, 300);
}

TEST(LaserSimulatorTest, SeesOnlyObstaclesAboveTheScanPlane) {
  // A 0.1 m high kerb across the room: below the 0.2 m scan plane.
  WorldParams params = testing::PlainWorldParams();
  WorldRegionParams kerb;
  kerb.name = "kerb";
  kerb.x_min = 5.0;
  kerb.x_max = 5.5;
  kerb.y_min = 0.0;
  kerb.y_max = 5.0;
  kerb.height = 0.1;
  params.regions.push_back(kerb);
  const World world(params, testing::WithSolid(testing::BoxRoomMap(0.0, 0.0, 8.0, 5.0), 5.0, 0.0, 5.5, 5.0));
  LaserSimParams p;
  p.laser_in_base = Pose3{0.0, 0.0, 0.2, 0.0, 0.0, 0.0};
  std::vector<float> r;
  LaserSimulator(p, world).scan(Pose2(2.0, 2.5, 0.0), nullptr, &r);
  EXPECT_NEAR(r[270], 6.0, 1e-5);  // to the far wall, over the kerb
  p.laser_in_base.z = 0.05;          // a laser below the kerb's top sees it
  LaserSimulator(p, world).scan(Pose2(2.0, 2.5, 0.0), nullptr, &r);
  EXPECT_NEAR(r[270], 3.0, 1e-5);
}

TEST(LaserSimulatorTest, ValidationNamesTheField) {
  LaserSimParams p;
  p.rate = 0.0;
  p.range_max = 0.01;
  p.no_return = "zero";
  p.laser_in_base.pitch = 0.2;
  const auto errors = ValidateLaserSimParams(p);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_NE(errors[0].find("sensors.laser.rate (0)"), std::string::npos) << errors[0];
  const auto world = BoxWorld();
  EXPECT_THROW(LaserSimulator(p, *world), std::invalid_argument);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
