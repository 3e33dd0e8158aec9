// Tests include/tag_amcl/filter/sensor_model.h: names, validation, factory.
#include "tag_amcl/filter/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tag_amcl/filter/beam_model.h"
#include "tag_amcl/filter/likelihood_field_model.h"
#include "tag_amcl/filter/likelihood_field_prob_model.h"
#include "testing/validation_cases.h"
#include "testing/worlds.h"

namespace tag_amcl {
namespace {

TEST(ParseLaserModelType, AmclNames) {
  LaserModelType t = LaserModelType::kBeam;
  ASSERT_TRUE(ParseLaserModelType("likelihood_field", &t));
  EXPECT_EQ(t, LaserModelType::kLikelihoodField);
  ASSERT_TRUE(ParseLaserModelType("likelihood_field_prob", &t));
  EXPECT_EQ(t, LaserModelType::kLikelihoodFieldProb);
  ASSERT_TRUE(ParseLaserModelType("beam", &t));
  EXPECT_EQ(t, LaserModelType::kBeam);
  EXPECT_FALSE(ParseLaserModelType("sonar", &t));
  EXPECT_EQ(t, LaserModelType::kBeam);
}

TEST(LaserModelType, ToStringRoundTrips) {
  for (LaserModelType t :
       {LaserModelType::kLikelihoodField, LaserModelType::kLikelihoodFieldProb, LaserModelType::kBeam}) {
    LaserModelType parsed = t == LaserModelType::kBeam ? LaserModelType::kLikelihoodField : LaserModelType::kBeam;
    ASSERT_TRUE(ParseLaserModelType(ToString(t), &parsed));
    EXPECT_EQ(parsed, t);
  }
}

TEST(ValidateLaserModelParams, DefaultsAreValid) {
  EXPECT_TRUE(ValidateLaserModelParams(LaserModelParams()).empty());
}

TEST(ValidateLaserModelParams, EachBadValueIsNamed) {
  const std::vector<testing::ValidationCase<LaserModelParams>> cases = {
      {"laser_max_beams", [](LaserModelParams* p) { p->beams.max_beams = 0; }},
      {"laser_min_range", [](LaserModelParams* p) { p->beams.min_range = NAN; }},
      {"laser_max_range", [](LaserModelParams* p) { p->beams.max_range = INFINITY; }},
      {"laser_min_range", [](LaserModelParams* p) { p->beams.min_range = 5; p->beams.max_range = 4; }},
      {"laser_z_hit", [](LaserModelParams* p) { p->z_hit = 1.5; }},
      {"laser_z_short", [](LaserModelParams* p) { p->z_short = -0.1; }},
      {"laser_z_max", [](LaserModelParams* p) { p->z_max = NAN; }},
      {"laser_z_rand", [](LaserModelParams* p) { p->z_rand = 2; }},
      {"laser_z_hit + laser_z_rand", [](LaserModelParams* p) { p->z_hit = 0; p->z_rand = 0; }},
      {"laser_sigma_hit", [](LaserModelParams* p) { p->sigma_hit = 0; }},
      {"laser_lambda_short", [](LaserModelParams* p) { p->lambda_short = -1; }},
      {"laser_likelihood_max_dist", [](LaserModelParams* p) { p->likelihood_max_dist = 100; }},
      {"laser_likelihood_max_dist", [](LaserModelParams* p) { p->likelihood_max_dist = 0; }},
      {"beam_skip_distance", [](LaserModelParams* p) { p->beam_skip_distance = 0; }},
      {"beam_skip_threshold", [](LaserModelParams* p) { p->beam_skip_threshold = 1.2; }},
      {"beam_skip_error_threshold", [](LaserModelParams* p) { p->beam_skip_error_threshold = -0.2; }},
  };
  testing::ExpectEveryCaseReported(cases, [](const LaserModelParams& p) { return ValidateLaserModelParams(p); });
}

TEST(ValidateLaserModelParams, NonPositiveRangeLimitsMeanUseTheSensors) {
  LaserModelParams p;
  p.beams.min_range = -1;
  p.beams.max_range = -1;
  EXPECT_TRUE(ValidateLaserModelParams(p).empty());
  p.beams.min_range = 0.5;  // only one given: nothing to compare
  EXPECT_TRUE(ValidateLaserModelParams(p).empty());
}

TEST(CreateSensorModel, MakesTheRequestedKind) {
  const OccupancyMap map = testing::RoomMap();
  const LikelihoodField field(map, 2.0);
  LaserModelParams p;
  p.type = LaserModelType::kLikelihoodField;
  auto lf = CreateSensorModel(p, map, field);
  EXPECT_NE(dynamic_cast<LikelihoodFieldModel*>(lf.get()), nullptr);
  EXPECT_FALSE(lf->usesMaxRangeReadings());
  p.type = LaserModelType::kLikelihoodFieldProb;
  auto prob = CreateSensorModel(p, map, field);
  EXPECT_NE(dynamic_cast<LikelihoodFieldProbModel*>(prob.get()), nullptr);
  EXPECT_FALSE(prob->usesMaxRangeReadings());
  p.type = LaserModelType::kBeam;
  auto beam = CreateSensorModel(p, map, field);
  EXPECT_NE(dynamic_cast<BeamModel*>(beam.get()), nullptr);
  EXPECT_TRUE(beam->usesMaxRangeReadings());
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
