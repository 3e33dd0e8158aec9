#pragma once
// One camera frame in, the robot's map pose out: detect every AprilTag of the
// tag map's families, solve each tag's pose from its corners, look at it from
// base_link, and solve the robot pose from all known tags (two: the dual-tag
// solver; three or more: RANSAC + weighted alignment, multi_tag_solver.h).
// Also measures the pose of every station whose tags are seen in pairs.
// ROS-free: tag_localizer_node wraps it, tests and the Fig. 19 tool call it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/camera/camera_calibration.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/tags/apriltag_detector.h"
#include "tag_amcl/tags/station_pose.h"
#include "tag_amcl/tags/tag_map.h"
#include "tag_amcl/tags/tag_observation.h"
#include "tag_amcl/tags/tag_pose_estimator.h"
#include "tag_amcl/tags/tag_pose_solution.h"
#include "tag_amcl/tags/tag_solver_params.h"

namespace tag_amcl {

struct TagFrameLocalizerParams {
  // Detector settings; `family` is ignored: one detector runs per family in
  // the tag map.
  AprilTagDetectorParams detector;
  TagSolverParams solver;
  // A tag whose solved corners reproject farther than this (RMS, px) from
  // the detected ones is not trusted (a warped or partly hidden tag).
  double max_reprojection_error = 2.0;
};

std::vector<std::string> ValidateTagFrameLocalizerParams(const TagFrameLocalizerParams& params);

// What became of one detection.
struct TagRecord {
  TagDetection detection;
  bool known = false;          // in the tag map
  std::string station;         // from the tag map
  bool measured = false;       // its 3D pose was solved
  Eigen::Isometry3d tag_in_camera = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tag_in_base = Eigen::Isometry3d::Identity();
  double reprojection_error = 0.0;  // px
  TagObservation observation;       // valid when measured
  double position_sigma = 0.0;      // m, the noise model at its range and incidence
  bool used = false;                // in the frame's pose solution
  std::string reason;               // why not used ("" when used)
};

struct TagFrameResult {
  std::vector<TagRecord> tags;
  TagPoseSolution solution;  // ok only for a consistent solution of >= 2 tags
  std::string solver;        // "dual", "multi" or "" when none ran
  std::vector<StationSighting> stations;
};

class TagFrameLocalizer {
 public:
  // Throws std::invalid_argument on invalid parameters, an empty tag map or
  // an invalid calibration.
  TagFrameLocalizer(TagMap tag_map, const TagFrameLocalizerParams& params,
                    const CameraCalibration& calibration);

  // A new calibration (camera_info changed); throws like the constructor.
  void setCalibration(const CameraCalibration& calibration);
  const CameraCalibration& calibration() const { return estimator_->calibration(); }

  // `gray8`: CV_8UC1 raw image of the calibrated camera;
  // `camera_optical_in_base`: the camera's optical frame in base_link.
  TagFrameResult process(const cv::Mat& gray8, const Eigen::Isometry3d& camera_optical_in_base);

  const TagMap& tagMap() const { return tag_map_; }
  const TagFrameLocalizerParams& params() const { return params_; }

 private:
  void measure(TagRecord* record, const Eigen::Isometry3d& camera_optical_in_base) const;
  void measureStations(TagFrameResult* result) const;

  TagMap tag_map_;
  TagFrameLocalizerParams params_;
  std::map<std::string, AprilTagDetector> detectors_;  // per family in the tag map
  std::unique_ptr<TagPoseEstimator> estimator_;
  Rng rng_{0};  // RANSAC pairs (only with more pairs than ransac_max_iterations)
};

}  // namespace tag_amcl
