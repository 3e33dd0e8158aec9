#pragma once
// Renders the omnicamera's image (OmniCameraModel): the walls around the
// robot as seen in the mirror, inside the calibrated annulus. Vertical edges
// of the world (corners, door frames, where paints meet) come out as radial
// lines, which is what the second paper's feature extractor looks for
// (Siemiątkowska §3, Fig. 5-6). Inside r_min the camera sees the robot
// itself (a dark disc), outside r_max the mirror's rim (black). Tags are not
// drawn: at the omnicamera's resolution they are a few pixels of the
// machine's front face.

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/camera/omni_camera_model.h"
#include "tag_amcl/sim/scene_renderer.h"
#include "tag_amcl/sim/world.h"

namespace tag_amcl {

struct OmniCameraRenderParams {
  std::string encoding = "mono8";  // mono8 | bgr8
  SceneRenderParams scene;         // edge_samples, edge_threshold
  double gain = 1.0;
  double noise_sigma = 2.0;        // grey levels
  float robot_grey = 40.0f;        // inside r_min
  float rim_grey = 0.0f;           // outside r_max
};

std::vector<std::string> ValidateOmniCameraRenderParams(const OmniCameraRenderParams& params,
                                                        const std::string& prefix = "sensors.omnicam.");

class OmniCameraRenderer {
 public:
  // `omnicam_in_base`: omnicam_link (the mirror's focus, axes as base_link)
  // in base_link. Throws std::invalid_argument on bad parameters.
  OmniCameraRenderer(const OmniCameraRenderParams& params, const OmniCameraCalibration& calibration,
                     const Eigen::Isometry3d& omnicam_in_base, const World& world);

  void render(const Pose2& base_in_map, Rng* rng, cv::Mat* image);

  const OmniCameraModel& model() const { return model_; }
  const Eigen::Isometry3d& omnicamInBase() const { return omnicam_in_base_; }
  int lastSceneEdgePixels() const { return scene_->lastEdgePixels(); }

 private:
  const OmniCameraRenderParams params_;
  const OmniCameraModel model_;
  const Eigen::Isometry3d omnicam_in_base_;
  int channels_ = 1;
  std::unique_ptr<SceneRenderer> scene_;
  std::vector<uint8_t> region_;  // per pixel: 0 annulus, 1 robot, 2 rim
  std::vector<float> color_, depth_;
};

}  // namespace tag_amcl
