#pragma once
// Pose of one detected tag in the camera's optical frame from its four
// corners in the raw (unrectified) image, with the reprojection error that
// says how well it fits; a degenerate quad or a failed solve is refused with
// the reason. estimate() is const and keeps no state between calls.
//
// The corners are undistorted with the camera's calibration (cv::undistortPoints;
// distortion models plumb_bob, rational_polynomial, equidistant, none), then
// cv::solvePnP(SOLVEPNP_IPPE_SQUARE) solves the pose from the normalised
// corners (identity camera matrix). Both IPPE solutions are refined by
// Levenberg-Marquardt (solvePnPRefineLM) and the one with the smaller
// reprojection error through the full camera model is kept: IPPE's
// homography fit is not the least-squares pose for noisy corners (docs/tags.md).
//
// Tag frame: origin the tag centre, x right, y up, z out of the printed face
// (the simulator's WorldTag frame). Detection corner i is at
//   0: (-s/2, -s/2)  1: (s/2, -s/2)  2: (s/2, s/2)  3: (-s/2, s/2)
// (libapriltag's order: bottom-left, bottom-right, top-right, top-left).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

#include "tag_amcl/camera/camera_calibration.h"
#include "tag_amcl/camera/lens_distortion.h"
#include "tag_amcl/tags/apriltag_detector.h"
#include "tag_amcl/tags/tag_observation.h"

namespace tag_amcl {

class TagPoseEstimator {
 public:
  // The calibration must pass ValidateCameraCalibration (throws
  // std::invalid_argument otherwise). Its K and D are used; R and P are not
  // (corners are taken in the raw image the calibration describes).
  explicit TagPoseEstimator(const CameraCalibration& calibration);

  // tag_in_camera: the tag frame in the camera optical frame (z forward,
  // x right, y down), for a tag of edge `tag_size` (m, black border as
  // libapriltag measures it). reprojection_error_px: RMS distance between the
  // detected corners and the solved tag's corners projected through the full
  // (distorted) camera model. Returns false with why_not set for NaN/inf
  // corners, a degenerate quad (area or edge below a pixel, self-crossing),
  // tag_size <= 0 or non-finite, undistortion or PnP failure. Output pointers
  // may be null.
  bool estimate(const TagDetection& detection, double tag_size, Eigen::Isometry3d* tag_in_camera,
                double* reprojection_error_px, std::string* why_not) const;

  const CameraCalibration& calibration() const { return calibration_; }

 private:
  CameraCalibration calibration_;
  LensDistortion lens_;
};

// The detection seen from base_link (x forward, y left, z up; the floor is
// z = 0): center_in_base the tag centre in base_link, position_in_base its
// (x, y) (the centre projected onto the floor plane), normal_yaw_in_base the
// yaw of the tag's z axis projected onto the floor, range the floor-plane
// distance |position_in_base| (TagObservation::range()), incidence the angle
// between the tag's normal and the line of sight from the camera to the tag
// centre (rad, 0 = seen head-on). id and family copied from the detection.
TagObservation ObserveTagInBase(const TagDetection& detection, const Eigen::Isometry3d& tag_in_camera,
                                const Eigen::Isometry3d& camera_optical_in_base);

}  // namespace tag_amcl
