#pragma once
// Renders what the robot's C920 sees: the world through a pinhole camera with
// plumb_bob distortion (PinholeCameraModel), AprilTags drawn from
// libapriltag's own code tables, pixel noise, optional motion blur. The same
// poses and Rng state give the same image; the world must outlive the
// renderer, which keeps per-frame scratch (one per thread).
//
// Walls and floor come from SceneRenderer. Each tag is then projected, and
// only the pixels of its bounding box are visited: a pixel whose four
// corners fall in the same tag cell takes that cell's shade, a pixel across
// a cell or border edge is supersampled with n x n rays on a sheared grid
// (ray / tag-plane intersections; every ray in its own sub-pixel row and
// column), which is what makes the detector's sub-pixel edge fit
// behave as on a real image. A tag is hidden where the scene in front of it
// is nearer (a machine, a wall).

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/camera/camera_calibration.h"
#include "tag_amcl/camera/pinhole_camera_model.h"
#include "tag_amcl/sim/scene_renderer.h"
#include "tag_amcl/sim/shading.h"
#include "tag_amcl/sim/world.h"

namespace tag_amcl {

struct CameraRenderParams {
  std::string encoding = "mono8";  // mono8 | bgr8 (sensor_msgs/Image encodings)
  // n x n samples in a tag pixel across an edge (sheared grid: an edge
  // parallel to the pixel grid is placed to 1/n^2 px). 4 left far tags'
  // range with a pixel-phase error of ~0.02 px (docs/tag_accuracy.md).
  int tag_supersampling = 8;
  SceneRenderParams scene;         // walls and floor (edge_samples, threshold)
  float tag_white = 235.0f;        // albedo of the printed white (0..255)
  float tag_black = 22.0f;         // albedo of the printed black
  double gain = 1.0;               // exposure: rendered value = gain * shade
  double noise_sigma = 2.0;        // grey levels, Gaussian per pixel and channel
  // Motion blur: the frame is the mean of `motion_blur_samples` renders over
  // the exposure ending at the stamp. 0: off (a sharp frame at the stamp).
  double motion_blur_exposure = 0.0;  // s
  int motion_blur_samples = 4;
  double occlusion_tolerance = 0.03;  // m: a tag this far behind the scene still shows
};

std::vector<std::string> ValidateCameraRenderParams(const CameraRenderParams& params,
                                                    const std::string& prefix = "sensors.camera.");

class CameraRenderer {
 public:
  // `optical_in_base`: the camera's optical frame (z forward, x right,
  // y down) in base_link. Throws std::invalid_argument on bad parameters.
  CameraRenderer(const CameraRenderParams& params, const CameraCalibration& calibration,
                 const Eigen::Isometry3d& optical_in_base, const World& world);

  // One frame with base_link at each of `base_in_map` (one pose: sharp; more:
  // their mean, for motion blur), noise from `rng` (nullptr: none). The image
  // is CV_8UC1 (mono8) or CV_8UC3 (bgr8).
  void render(const std::vector<Pose2>& base_in_map, Rng* rng, cv::Mat* image);
  void render(const Pose2& base_in_map, Rng* rng, cv::Mat* image) {
    render(std::vector<Pose2>{base_in_map}, rng, image);
  }

  // Rolling shutter: row band b of `band_poses.size()` equal bands (top to
  // bottom) sees the tags from band_poses[b]; walls and floor are rendered
  // once from the middle band's pose (what the tag detector sees is the
  // tags; their white border is part of the pattern).
  void renderRollingShutter(const std::vector<Pose2>& band_poses, Rng* rng, cv::Mat* image);
  // Tags not drawn in the next renders (a person stands between the camera
  // and them; the scene's clutter).
  void setHiddenTags(std::vector<int> ids) { hidden_tags_ = std::move(ids); }

  const PinholeCameraModel& model() const { return model_; }
  const CameraCalibration& calibration() const { return calibration_; }
  const CameraRenderParams& params() const { return params_; }
  const Eigen::Isometry3d& opticalInBase() const { return optical_in_base_; }
  int channels() const { return channels_; }
  // Pixels of the last frame that were supersampled (scene edges, tag edges).
  int lastSceneEdgePixels() const { return scene_->lastEdgePixels(); }
  int lastTagEdgePixels() const { return last_tag_edges_; }

 private:
  std::vector<int> hidden_tags_;
  // Tags into the rows [row_begin, row_end) (default: all).
  void renderTags(const Pose2& base_in_map, float* color, const float* depth, int row_begin = 0,
                  int row_end = -1);
  void finish(const float* frame, Rng* rng, cv::Mat* image) const;

  const CameraRenderParams params_;
  const CameraCalibration calibration_;
  const PinholeCameraModel model_;
  const Eigen::Isometry3d optical_in_base_;
  const World& world_;
  int channels_ = 1;
  // Unit rays (optical frame) through the (w+1) x (h+1) pixel corners.
  std::vector<Eigen::Vector3f> corner_rays_;
  std::unique_ptr<SceneRenderer> scene_;
  std::vector<float> color_, depth_, accum_;
  std::vector<int> classes_;
  int last_tag_edges_ = 0;
  Shading light_;
};

}  // namespace tag_amcl
