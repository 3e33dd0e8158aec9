#pragma once
// Test scenes for the detector and the pose estimator: tags in a room seen
// by the simulator's C920 (config/cameras/c920_1280x720.yaml, raw images
// with its plumb_bob distortion), with the true pose of every tag in the
// camera frame; and fronto-parallel tag images drawn cell by cell.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tag_amcl/camera/camera_calibration.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/sim/camera_renderer.h"
#include "tag_amcl/sim/pose3.h"
#include "tag_amcl/tags/tag_family.h"
#include "tag_amcl/sim/world.h"
#include "unit/sim/sim_test_worlds.h"

namespace tag_amcl {
namespace testing {

inline std::string C920Calibration720() {
  return std::string(TAG_AMCL_SOURCE_DIR) + "/config/cameras/c920_1280x720.yaml";
}

// camera_link 0.1 m ahead of base_link at 0.45 m, level (the Robotino's mast).
inline Eigen::Isometry3d C920OpticalInBase() {
  return Pose3{0.10, 0.0, 0.45, 0.0, 0.0, 0.0}.toIsometry() * OpticalFrameInBodyFrame();
}

inline WorldTagParams Tag(int id, const Pose3& pose_in_map, double size = 0.16,
                          const std::string& family = "tag36h11") {
  WorldTagParams t;
  t.id = id;
  t.family = family;
  t.size = size;
  t.pose_in_map = pose_in_map;
  return t;
}

// A 8 m x 6 m room (free x in [0, 8], y in [-3, 3]) holding `tags`, seen by
// the C920 from base_link at `base_in_map`.
class RenderedTagScene {
 public:
  explicit RenderedTagScene(const std::vector<WorldTagParams>& tags,
                            const std::string& calibration_file = C920Calibration720()) {
    WorldParams p = PlainWorldParams();
    p.tags = tags;
    world_ = std::make_unique<World>(p, BoxRoomMap(0.0, -3.0, 8.0, 3.0));
    calibration_ = LoadCameraCalibration(calibration_file);
    renderer_ = std::make_unique<CameraRenderer>(CameraRenderParams{}, calibration_, C920OpticalInBase(), *world_);
  }

  // A mono8 frame; pixel noise from `seed` (0: no noise).
  cv::Mat render(const Pose2& base_in_map, uint64_t seed = 1) {
    cv::Mat image;
    if (seed == 0) {
      renderer_->render(base_in_map, nullptr, &image);
    } else {
      Rng rng(seed);
      renderer_->render(base_in_map, &rng, &image);
    }
    return image;
  }

  // The true pose of world tag `index` in the camera's optical frame.
  Eigen::Isometry3d tagInCamera(size_t index, const Pose2& base_in_map) const {
    return (ToIsometry3(base_in_map) * C920OpticalInBase()).inverse() * world_->tags().at(index).tag_in_map;
  }

  const World& world() const { return *world_; }
  const CameraCalibration& calibration() const { return calibration_; }
  const CameraRenderer& renderer() const { return *renderer_; }

 private:
  std::unique_ptr<World> world_;
  CameraCalibration calibration_;
  std::unique_ptr<CameraRenderer> renderer_;
};

// A fronto-parallel image of tag `id` of `family`, `cell_px` pixels per
// cell, on a grey margin of two cells; the cells in `flipped` (col, row of
// the printed pattern) are painted the other colour; `white` and `black`
// grey levels.
inline cv::Mat DrawTag(const std::string& family, int id, int cell_px,
                       const std::vector<std::pair<int, int>>& flipped = {}, int white = 235, int black = 22) {
  const TagPattern pattern = TagFamily(family).pattern(id);
  const int margin = 2 * cell_px;
  const int side = pattern.total_width * cell_px + 2 * margin;
  cv::Mat image(side, side, CV_8UC1, cv::Scalar((white + black) / 2));
  for (int row = 0; row < pattern.total_width; ++row) {
    for (int col = 0; col < pattern.total_width; ++col) {
      bool is_white = pattern.at(col, row) != 0;
      for (const auto& f : flipped) {
        if (f.first == col && f.second == row) is_white = !is_white;
      }
      cv::rectangle(image, cv::Rect(margin + col * cell_px, margin + row * cell_px, cell_px, cell_px),
                    cv::Scalar(is_white ? white : black), cv::FILLED);
    }
  }
  return image;
}

}  // namespace testing
}  // namespace tag_amcl
