// The C920 renderer against the real detector: tags drawn from libapriltag's
// code tables are found by libapriltag's tag36h11 detector with the right id
// and corners where the camera model projects them.

#include "tag_amcl/sim/camera_renderer.h"

#include <apriltag/apriltag.h>
// The family headers of older libapriltag (Debian 11's 0.10) lack the
// extern "C" guard that apriltag.h has.
extern "C" {
#include <apriltag/tag36h11.h>
}
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <memory>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "sim_test_worlds.h"
#include "tag_amcl/sim/omni_camera_renderer.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/sim/simulator.h"
#include "tag_amcl/camera/camera_calibration.h"
#include "tag_amcl/sim/pose3.h"
#include "tag_amcl/tags/tag_family.h"

namespace tag_amcl {
namespace {

const std::string kConfig = std::string(TAG_AMCL_SOURCE_DIR) + "/config/cameras/";

// libapriltag's tag36h11 detector at full resolution (decimation would cost
// corner accuracy, and the test is about the renderer's geometry).
class Detector {
 public:
  Detector() : family_(tag36h11_create()), detector_(apriltag_detector_create()) {
    apriltag_detector_add_family(detector_, family_);
    detector_->quad_decimate = 1.0f;
    detector_->quad_sigma = 0.0f;
    detector_->refine_edges = 1;
    detector_->nthreads = 1;
  }
  ~Detector() {
    apriltag_detector_destroy(detector_);
    tag36h11_destroy(family_);
  }
  struct Found {
    int id;
    int hamming;
    std::array<Eigen::Vector2d, 4> corners;
  };
  std::vector<Found> detect(const cv::Mat& gray) {
    image_u8_t im{gray.cols, gray.rows, static_cast<int32_t>(gray.step[0]), gray.data};
    zarray_t* detections = apriltag_detector_detect(detector_, &im);
    std::vector<Found> out;
    for (int k = 0; k < zarray_size(detections); ++k) {
      apriltag_detection_t* d;
      zarray_get(detections, k, &d);
      Found f{d->id, d->hamming, {}};
      for (int c = 0; c < 4; ++c) f.corners[c] = Eigen::Vector2d(d->p[c][0], d->p[c][1]);
      out.push_back(f);
    }
    apriltag_detections_destroy(detections);
    return out;
  }

 private:
  apriltag_family_t* family_;
  apriltag_detector_t* detector_;
};

// A room whose west wall (x = 0) carries tags facing +x at camera height,
// optionally with a pillar [x0, x1] x [y0, y1] in the room.
struct TagWall {
  explicit TagWall(std::vector<std::pair<int, double>> tags_at_y, double size = 0.16, double z = 0.45,
                   std::array<double, 4> pillar = {{0, 0, 0, 0}}) {
    WorldParams p = testing::PlainWorldParams();
    for (const auto& [id, y] : tags_at_y) {
      WorldTagParams t;
      t.id = id;
      t.size = size;
      t.pose_in_map = Pose3{0.0, y, z, 0.0, 0.0, 0.0};
      p.tags.push_back(t);
    }
    OccupancyMap map = testing::BoxRoomMap(0.0, -3.0, 8.0, 3.0);
    if (pillar[1] > pillar[0]) map = testing::WithSolid(map, pillar[0], pillar[2], pillar[1], pillar[3]);
    world = std::make_unique<World>(p, std::move(map));
  }
  std::unique_ptr<World> world;
};

// camera_link 0.1 m ahead of base_link at 0.45 m, level: optical in base.
Eigen::Isometry3d OpticalInBase(double pitch = 0.0) {
  return Pose3{0.10, 0.0, 0.45, 0.0, pitch, 0.0}.toIsometry() * OpticalFrameInBodyFrame();
}

// Expected detection corners: the tag's corners projected by the model.
std::array<Eigen::Vector2d, 4> Projected(const WorldTag& tag, const PinholeCameraModel& model,
                                         const Pose2& base_in_map, const Eigen::Isometry3d& optical_in_base) {
  const Eigen::Isometry3d map_in_optical = (ToIsometry3(base_in_map) * optical_in_base).inverse();
  std::array<Eigen::Vector2d, 4> out;
  const auto corners = tag.cornersInMap();
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(model.project(map_in_optical * corners[k], &out[k]));
  return out;
}

// libapriltag puts pixel centres at (0.5, 0.5) (AprilRobotics/apriltag
// issue #121); ROS and OpenCV at (0, 0). Its corners minus this offset are
// in the camera model's convention.
const Eigen::Vector2d kApriltagPixelOffset(0.5, 0.5);

struct CornerErrors {
  double max_px = 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
};

CornerErrors Compare(const Detector::Found& found, const std::array<Eigen::Vector2d, 4>& expected) {
  CornerErrors e;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d d = (found.corners[k] - kApriltagPixelOffset) - expected[k];
    e.max_px = std::max(e.max_px, d.norm());
    e.mean += d / 4.0;
  }
  return e;
}

TEST(TagFamilyTest, PatternIsLibapriltagsOwnImage) {
  for (const char* name : {"tag36h11", "tag25h9", "tag16h5", "tagStandard41h12", "tagCircle21h7"}) {
    const TagFamily family(name);
    for (int id : {0, 1, 7, 42}) {
      if (id >= family.codeCount()) continue;
      const TagPattern pattern = family.pattern(id);
      image_u8_t* im = apriltag_to_image(const_cast<apriltag_family_t*>(family.raw()), id);
      ASSERT_EQ(im->width, pattern.total_width);
      for (int row = 0; row < im->height; ++row) {
        for (int col = 0; col < im->width; ++col) {
          EXPECT_EQ(im->buf[row * im->stride + col] ? 1 : 0, pattern.at(col, row))
              << name << " id " << id << " cell " << col << "," << row;
        }
      }
      // image_u8_destroy lives in libapriltag-utils on Debian; the image is
      // two calloc'd blocks (apriltag's image_u8_create_stride).
      free(im->buf);
      free(im);
    }
  }
  // tag36h11: a white ring outside the black border, as the spec requires.
  const TagPattern p = TagFamily("tag36h11").pattern(3);
  EXPECT_EQ(p.total_width, 10);
  EXPECT_EQ(p.width_at_border, 8);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(p.at(k, 0), 1);
    EXPECT_EQ(p.at(k, 9), 1);
    EXPECT_EQ(p.at(0, k), 1);
    EXPECT_EQ(p.at(9, k), 1);
  }
  for (int k = 1; k < 9; ++k) {
    EXPECT_EQ(p.at(k, 1), 0);
    EXPECT_EQ(p.at(k, 8), 0);
    EXPECT_EQ(p.at(1, k), 0);
    EXPECT_EQ(p.at(8, k), 0);
  }
  EXPECT_THROW(TagFamily("tag99h99"), std::invalid_argument);
  EXPECT_THROW(TagFamily("tag36h11").pattern(587), std::out_of_range);
}

struct DetectionCase {
  double distance;   // m, camera to wall
  double lateral;    // m, robot offset along the wall
  double yaw;        // rad, robot heading off the wall normal
  double tolerance;  // px
};

void ExpectDetectedAt(const DetectionCase& c, const std::string& calibration_file, const std::string& encoding) {
  const TagWall wall({{5, 0.3}, {6, -0.3}});
  const CameraCalibration calibration = LoadCameraCalibration(kConfig + calibration_file);
  CameraRenderParams params;
  params.encoding = encoding;
  const Eigen::Isometry3d optical_in_base = OpticalInBase();
  CameraRenderer renderer(params, calibration, optical_in_base, *wall.world);
  // base_link so that the camera is `distance` from the wall, facing it.
  const Pose2 base(c.distance + 0.10 * std::cos(c.yaw), c.lateral + 0.10 * std::sin(c.yaw), M_PI + c.yaw);
  Rng rng(11);
  cv::Mat image;
  renderer.render(base, &rng, &image);
  cv::Mat gray = image;
  if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  Detector detector;
  const auto found = detector.detect(gray);
  ASSERT_EQ(found.size(), 2u) << "distance " << c.distance << " m";
  for (const Detector::Found& f : found) {
    const auto it = std::find_if(wall.world->tags().begin(), wall.world->tags().end(),
                                 [&](const WorldTag& t) { return t.id == f.id; });
    ASSERT_NE(it, wall.world->tags().end()) << "detected id " << f.id << " is not in the world";
    EXPECT_EQ(f.hamming, 0);
    const CornerErrors e = Compare(f, Projected(*it, renderer.model(), base, optical_in_base));
    EXPECT_LE(e.max_px, c.tolerance) << "tag " << f.id << " at " << c.distance << " m, lateral "
                                     << c.lateral << ", yaw " << c.yaw << ": mean error ("
                                     << e.mean.x() << ", " << e.mean.y() << ") px";
    std::printf("[ corners  ] %s %s tag %d at %.1f m, lateral %.2f m, yaw %.2f: max %.3f px, mean (%.3f, %.3f)\n",
                calibration_file.c_str(), encoding.c_str(), f.id, c.distance, c.lateral, c.yaw, e.max_px,
                e.mean.x(), e.mean.y());
  }
}

TEST(CameraRendererTest, DetectedWithin05PixelAt1m) {
  ExpectDetectedAt({1.0, 0.0, 0.0, 0.5}, "c920_1280x720.yaml", "mono8");
  ExpectDetectedAt({1.0, 0.25, 0.2, 0.5}, "c920_1280x720.yaml", "mono8");
  ExpectDetectedAt({1.0, -0.3, -0.3, 0.5}, "c920_1280x720.yaml", "bgr8");
}

TEST(CameraRendererTest, DetectedWithin1PixelAt5m) {
  ExpectDetectedAt({5.0, 0.0, 0.0, 1.0}, "c920_1280x720.yaml", "mono8");
  ExpectDetectedAt({5.0, 0.8, 0.15, 1.0}, "c920_1280x720.yaml", "mono8");
}

TEST(CameraRendererTest, DetectedAt1080p) {
  ExpectDetectedAt({1.0, 0.0, 0.0, 0.5}, "c920_1920x1080.yaml", "mono8");
  ExpectDetectedAt({5.0, 0.3, 0.1, 1.0}, "c920_1920x1080.yaml", "bgr8");
}

TEST(CameraRendererTest, PixelCentresAreAtIntegerCoordinates) {
  // No distortion, f = 500 px, principal point (320, 240); the camera 2 m
  // in front of a 0.16 m tag on its axis. The printed square (0.2 m) spans
  // u in [295, 345]; cells are 5 px, so the black border starts at u = 300.
  CameraCalibration c;
  c.width = 640;
  c.height = 480;
  c.distortion_model = "none";
  c.K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  c.P.leftCols<3>() = c.K;
  const TagWall wall({{0, 0.0}});
  const Eigen::Isometry3d optical_in_base = OpticalInBase();
  CameraRenderer renderer(CameraRenderParams{}, c, optical_in_base, *wall.world);
  cv::Mat image;
  renderer.render(Pose2(2.1, 0.0, M_PI), nullptr, &image);  // no noise
  const int v = 222;  // through the top black border band (rows 220..225)
  const double white = image.at<uint8_t>(v, 297), black = image.at<uint8_t>(v, 310);
  const double wall_shade = image.at<uint8_t>(v, 290);
  ASSERT_GT(white - black, 100.0);
  // Pixel 300 covers [299.5, 300.5]: half white, half black.
  EXPECT_NEAR(image.at<uint8_t>(v, 300), (white + black) / 2, 1.5);
  EXPECT_NEAR(image.at<uint8_t>(v, 299), white, 1.5);
  EXPECT_NEAR(image.at<uint8_t>(v, 301), black, 1.5);
  // And the printed edge at u = 295 halves pixel 295 between wall and white.
  EXPECT_NEAR(image.at<uint8_t>(v, 295), (white + wall_shade) / 2, 1.5);
}

TEST(CameraRendererTest, TagBehindAPillarIsHidden) {
  // A pillar between the camera (x = 2) and the tag at y = 0.3 only.
  const TagWall wall({{5, 0.3}, {6, -0.3}}, 0.16, 0.45, {{0.9, 1.2, 0.15, 0.45}});
  CameraRenderer renderer(CameraRenderParams{}, LoadCameraCalibration(kConfig + "c920_1280x720.yaml"),
                          OpticalInBase(), *wall.world);
  Rng rng(1);
  cv::Mat image;
  renderer.render(Pose2(2.1, 0.0, M_PI), &rng, &image);
  Detector detector;
  const auto found = detector.detect(image);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 6);
}

TEST(CameraRendererTest, MotionBlurSmearsWhatMoves) {
  const TagWall wall({{5, 0.3}, {6, -0.3}});
  const CameraCalibration c = LoadCameraCalibration(kConfig + "c920_1280x720.yaml");
  CameraRenderer renderer(CameraRenderParams{}, c, OpticalInBase(), *wall.world);
  cv::Mat sharp, blurred;
  renderer.render(Pose2(2.1, 0.0, M_PI), nullptr, &sharp);
  // Turning at 1 rad/s during a 30 ms exposure: about 27 px of smear.
  std::vector<Pose2> poses;
  for (int k = 0; k < 8; ++k) poses.push_back(Pose2(2.1, 0.0, M_PI - 0.03 + 0.03 * (k + 0.5) / 8));
  renderer.render(poses, nullptr, &blurred);
  cv::Mat gx_sharp, gx_blurred;
  cv::Sobel(sharp, gx_sharp, CV_32F, 1, 0);
  cv::Sobel(blurred, gx_blurred, CV_32F, 1, 0);
  double max_sharp, max_blurred;
  cv::minMaxLoc(cv::abs(gx_sharp), nullptr, &max_sharp);
  cv::minMaxLoc(cv::abs(gx_blurred), nullptr, &max_blurred);
  EXPECT_LT(max_blurred, 0.5 * max_sharp);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The figures of the issue: one 1280x720 frame with two tags, one
// omnicamera frame, at a factory path point (one core).
TEST(CameraRendererTest, RenderTimes) {
  const Scenario s = LoadScenario(std::string(TAG_AMCL_SOURCE_DIR) + "/scenarios/factory.yaml");
  Simulator sim(s);
  const Pose2 pose = s.waypoints[3].pose;  // P2, facing M1's two tags
  Rng rng(1);
  cv::Mat image;
  std::vector<double> camera_ms, omni_ms;
  for (int k = 0; k < 21; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.cameraRenderer()->render(pose, &rng, &image);
    const auto t1 = std::chrono::steady_clock::now();
    sim.omniRenderer()->render(pose, &rng, &image);
    const auto t2 = std::chrono::steady_clock::now();
    camera_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    omni_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
  sim.cameraRenderer()->render(pose, &rng, &image);
  EXPECT_EQ(Detector().detect(image).size(), 2u);
  std::printf("[ timing   ] 1280x720 mono8 frame with 2 tags: median %.1f ms (goal <= 40 ms)\n", Median(camera_ms));
  std::printf("[ timing   ] 640x480 omnicamera frame: median %.1f ms\n", Median(omni_ms));
  // Only a gross regression fails here (a busy CI machine must not).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // Sanitizer builds (scripts/sanitize.sh) render ~100x slower: the frames are
  // rendered and checked above, their time is not.
#else
  EXPECT_LT(Median(camera_ms), 400.0);
#endif
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
