// TagCornerRefiner: on rendered C920 frames (raw, distorted, with pixel
// noise) the pattern alignment puts the corners closer to the truth than
// libapriltag's edge fit; the lens model matters near the image corner; and
// every refusal keeps the corners it was given.

#include "tag_amcl/tags/tag_corner_refiner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "tag_amcl/camera/lens_distortion.h"
#include "tag_amcl/tags/tag_family.h"
#include "tag_amcl/tags/apriltag_detector.h"
#include "unit/tags/rendered_tag_scene.h"

namespace tag_amcl {
namespace {

// Corner errors (px) against the projected truth, over every tag and seed.
struct CornerErrors {
  double sum = 0.0;
  double worst = 0.0;
  int corners = 0;
  int refined = 0;
  int tags = 0;
  double mean() const { return corners ? sum / corners : NAN; }
};

CornerErrors Measure(testing::RenderedTagScene& scene, const std::vector<Pose2>& bases, bool refine) {
  AprilTagDetectorParams params;
  params.refine_corners = refine;
  AprilTagDetector detector(params);
  detector.setCalibration(scene.calibration());
  CornerErrors e;
  for (const Pose2& base : bases) {
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      const Eigen::Isometry3d map_in_optical = (ToIsometry3(base) * testing::C920OpticalInBase()).inverse();
      for (const TagDetection& d : detector.detect(scene.render(base, seed))) {
        const WorldTag* tag = nullptr;
        for (const WorldTag& t : scene.world().tags()) {
          if (t.id == d.id) tag = &t;
        }
        EXPECT_NE(tag, nullptr) << "detected an id that is not in the scene: " << d.id;
        if (!tag) continue;
        const auto truth = tag->cornersInMap();
        ++e.tags;
        e.refined += d.corners_refined ? 1 : 0;
        for (int c = 0; c < 4; ++c) {
          Eigen::Vector2d expected;
          EXPECT_TRUE(scene.renderer().model().project(map_in_optical * truth[c], &expected));
          const double error = (d.corners[c] - expected).norm();
          e.sum += error;
          e.worst = std::max(e.worst, error);
          ++e.corners;
        }
      }
    }
  }
  return e;
}

// Four tags at 1.5-4.5 m, seen head-on and obliquely.
TEST(TagCornerRefinerTest, RenderedCornersCloserToTheTruthThanLibapriltags) {
  testing::RenderedTagScene scene({testing::Tag(1, Pose3{0.0, 0.3, 0.45, 0, 0, 0}),
                                   testing::Tag(2, Pose3{0.0, -0.3, 0.45, 0, 0, 0}),
                                   testing::Tag(3, Pose3{0.3, 1.2, 0.6, 0, 0, -0.5}),
                                   testing::Tag(4, Pose3{0.3, -1.2, 0.3, 0, 0, 0.6})});
  const std::vector<Pose2> bases = {Pose2(1.6, 0.0, M_PI), Pose2(2.8, 0.4, M_PI - 0.1), Pose2(4.6, -0.2, M_PI + 0.05)};
  const CornerErrors plain = Measure(scene, bases, false);
  const CornerErrors refined = Measure(scene, bases, true);
  std::printf("corner error vs truth: libapriltag mean %.3f px (worst %.3f), refined mean %.3f px (worst %.3f); "
              "%d of %d tags refined\n",
              plain.mean(), plain.worst, refined.mean(), refined.worst, refined.refined, refined.tags);
  ASSERT_GT(plain.tags, 30);
  EXPECT_EQ(refined.tags, plain.tags);
  EXPECT_EQ(refined.refined, refined.tags);  // every tag here is big enough and fully in view
  EXPECT_LT(refined.mean(), 0.6 * plain.mean());
  EXPECT_LT(refined.worst, plain.worst);
}

// Near the image corner the C920's distortion bends the tag's edges: the
// alignment is only right in undistorted coordinates.
TEST(TagCornerRefinerTest, LensModelMattersNearTheImageCorner) {
  testing::RenderedTagScene scene({testing::Tag(1, Pose3{0.0, 1.0, 0.95, 0.0, 0.0, 0.0})});
  const Pose2 base(2.1, 0.0, M_PI);  // the camera 2 m from the wall
  const cv::Mat image = scene.render(base, 1);
  AprilTagDetectorParams params;
  params.refine_corners = false;
  const std::vector<TagDetection> detections = AprilTagDetector(params).detect(image);
  ASSERT_EQ(detections.size(), 1u);
  const TagPattern pattern = TagFamily("tag36h11").pattern(1);
  TagCornerRefiner refiner{TagCornerRefinerParams{}};
  const LensDistortion lens(scene.calibration());
  auto with = detections[0].corners, without = detections[0].corners;
  std::string why;
  ASSERT_TRUE(refiner.refine(image, pattern, &lens, &with, &why)) << why;
  ASSERT_TRUE(refiner.refine(image, pattern, nullptr, &without, &why)) << why;
  const Eigen::Isometry3d map_in_optical = (ToIsometry3(base) * testing::C920OpticalInBase()).inverse();
  const auto truth = scene.world().tags()[0].cornersInMap();
  double error_with = 0.0, error_without = 0.0;
  for (int c = 0; c < 4; ++c) {
    Eigen::Vector2d expected;
    ASSERT_TRUE(scene.renderer().model().project(map_in_optical * truth[c], &expected));
    error_with = std::max(error_with, (with[c] - expected).norm());
    error_without = std::max(error_without, (without[c] - expected).norm());
  }
  std::printf("tag near the image corner: worst corner %.3f px with the lens model, %.3f px without\n", error_with,
              error_without);
  EXPECT_LT(error_with, 0.7 * error_without);
  EXPECT_LT(error_with, 0.2);
}

class RefusalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    image_ = testing::DrawTag("tag36h11", 5, 12);
    AprilTagDetectorParams params;
    params.refine_corners = false;
    const std::vector<TagDetection> d = AprilTagDetector(params).detect(image_);
    ASSERT_EQ(d.size(), 1u);
    corners_ = d[0].corners;
  }

  // Refines a copy of the detected corners; they must be unchanged on refusal.
  bool Refine(const cv::Mat& image, const TagPattern& pattern, const TagCornerRefinerParams& params,
              std::string* why) {
    auto corners = corners_;
    TagCornerRefiner refiner(params);
    const bool ok = refiner.refine(image, pattern, nullptr, &corners, why);
    if (!ok) {
      for (int c = 0; c < 4; ++c) EXPECT_EQ(corners[c], corners_[c]) << "corner " << c << " changed on refusal";
    }
    return ok;
  }

  cv::Mat image_;
  std::array<Eigen::Vector2d, 4> corners_;
};

TEST_F(RefusalTest, TheRightPatternIsAccepted) {
  std::string why;
  EXPECT_TRUE(Refine(image_, TagFamily("tag36h11").pattern(5), {}, &why)) << why;
}

TEST_F(RefusalTest, AnotherTagsPatternCorrelatesBadly) {
  std::string why;
  EXPECT_FALSE(Refine(image_, TagFamily("tag36h11").pattern(6), {}, &why));
  EXPECT_NE(why.find("correlation"), std::string::npos) << why;
}

TEST_F(RefusalTest, HalfHiddenTagIsRefused) {
  cv::Mat hidden = image_.clone();
  cv::rectangle(hidden, cv::Rect(0, 0, hidden.cols / 2, hidden.rows), cv::Scalar(128), cv::FILLED);
  std::string why;
  EXPECT_FALSE(Refine(hidden, TagFamily("tag36h11").pattern(5), {}, &why));
  EXPECT_FALSE(why.empty());
}

TEST_F(RefusalTest, SmallTagKeepsItsCorners) {
  TagCornerRefinerParams params;
  params.min_edge_px = 200.0;  // the drawn tag's edge is 8 x 12 px
  std::string why;
  EXPECT_FALSE(Refine(image_, TagFamily("tag36h11").pattern(5), params, &why));
  EXPECT_NE(why.find("min_edge_px"), std::string::npos) << why;
}

TEST_F(RefusalTest, NonFiniteCornerAndWrongImageTypeAreRefused) {
  TagCornerRefiner refiner{TagCornerRefinerParams{}};
  const TagPattern pattern = TagFamily("tag36h11").pattern(5);
  auto corners = corners_;
  corners[2].x() = NAN;
  std::string why;
  EXPECT_FALSE(refiner.refine(image_, pattern, nullptr, &corners, &why));
  EXPECT_NE(why.find("non-finite"), std::string::npos) << why;
  cv::Mat colour;
  cv::cvtColor(image_, colour, cv::COLOR_GRAY2BGR);
  corners = corners_;
  EXPECT_FALSE(refiner.refine(colour, pattern, nullptr, &corners, &why));
  EXPECT_NE(why.find("8-bit"), std::string::npos) << why;
}

// Found by fuzz_camera_info (test/fuzz/corpus/fuzz_camera_info/crash-fa3db58d...):
// a camera_info with fx = 1.9e185 passes validation; its lens put the tag's
// neighbourhood at infinity and the refiner cast inf to int (UB; a garbage
// region of interest without UBSan). Now refused, the corners kept.
TEST_F(RefusalTest, LensWithAbsurdFocalLengthIsRefusedNotCast) {
  CameraCalibration c;
  c.width = image_.cols;
  c.height = image_.rows;
  c.distortion_model = "plumb_bob";
  c.D = {0.092, -0.201, 0.0006, 0.0, 0.0};
  c.K << 1.8696057347150202e+185, 1.8910124250162856e+185, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0;
  // The fuzzer's camera_info (fx = 1.9e185) once reached the refiner, which
  // cast its box at infinity to int; the calibration is now refused first.
  try {
    const LensDistortion lens(c);
    FAIL() << "a lens with fx = 1.9e185 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("focal length"), std::string::npos) << e.what();
  }
}

TEST(TagCornerRefinerParamsTest, InvalidParametersAreNamed) {
  TagCornerRefinerParams p;
  EXPECT_TRUE(ValidateTagCornerRefinerParams(p).empty());
  p.template_blur = 0.0;
  p.max_corner_shift_px = 0.0;
  p.min_correlation = 2.0;
  const std::vector<std::string> errors = ValidateTagCornerRefinerParams(p);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("template_blur"), std::string::npos);
  EXPECT_THROW(TagCornerRefiner{p}, std::invalid_argument);
  AprilTagDetectorParams detector;
  detector.corner_refinement = p;
  EXPECT_EQ(ValidateAprilTagDetectorParams(detector).size(), 3u);
  detector.refine_corners = false;  // not used, not checked
  EXPECT_TRUE(ValidateAprilTagDetectorParams(detector).empty());
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
