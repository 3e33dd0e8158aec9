#pragma once
// RAII wrapper around libapriltag 3: one apriltag_detector_t with one tag
// family, configured from AprilTagDetectorParams, that turns an 8-bit gray
// image into plain TagDetection structs.
//
// Pixel convention: libapriltag reports corners and centre with the centre of
// pixel (u, v) at (u + 0.5, v + 0.5) (its quad fitter samples pixel corners);
// TagDetection follows OpenCV / image_geometry, centre of pixel (u, v) at
// integer (u, v), so the wrapper subtracts 0.5 from every coordinate. The
// corner order is libapriltag's: in image coordinates (y down) the corners
// wrap counter-clockwise as seen on the printed tag, starting at the tag's
// bottom-left (tag frame (-s/2, -s/2), see tag_pose_estimator.h), then
// bottom-right, top-right, top-left.

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/camera/camera_calibration.h"
#include "tag_amcl/tags/tag_corner_refiner.h"

namespace tag_amcl {

struct AprilTagDetectorParams {
  // Tag family: any of KnownTagFamilies() (tag_map.h).
  std::string family = "tag36h11";
  // Quads are searched on an image decimated by this factor (libapriltag's
  // quad_decimate, >= 1): faster, fewer far tags; decoding and refinement use
  // the full image.
  // Defaults 1.5 and 0.8 (libapriltag's: 2 and 0): on noisy frames the
  // unblurred quad search segments every flat wall's noise into thousands
  // of clusters, and decimating by 2 loses far oblique tags (docs/tags.md,
  // "Detector settings", for the figures).
  double quad_decimate = 1.5;
  // Gaussian blur (sigma, pixels of the decimated image) before quad search;
  // 0 = none, < 0 sharpens (libapriltag's quad_sigma; its header: "very noisy
  // images benefit from non-zero values (e.g. 0.8)"). With quad_decimate 1
  // libapriltag also decodes and refines the corners on the blurred pixels
  // (slightly less precise corners); decimated, it keeps the original.
  double quad_sigma = 0.8;
  // Worker threads of libapriltag (>= 1).
  int nthreads = 2;
  // Snap quad edges to strong gradients in the full image (libapriltag's
  // refine_edges); recommended with quad_decimate > 1.
  bool refine_edges = true;
  // Sharpening of the decoded bit samples (libapriltag's decode_sharpening, >= 0).
  double decode_sharpening = 0.25;
  // Detections with more corrected bits than this are dropped (0..3; the
  // family is created with error correction up to this many bits).
  int max_hamming = 0;
  // Detections whose decision_margin is below this are dropped (>= 0).
  double min_decision_margin = 20.0;
  // After decoding, align each tag's known pattern to the image for
  // sub-pixel corners (tag_corner_refiner.h); a refused alignment keeps
  // libapriltag's corners (TagDetection::corners_refined says which).
  bool refine_corners = true;
  TagCornerRefinerParams corner_refinement;
};

// Messages naming the field, the value and the rule; empty when valid.
std::vector<std::string> ValidateAprilTagDetectorParams(const AprilTagDetectorParams& params);

// The smallest image side detect() looks at: 16 pixels after decimation.
// libapriltag 3.3 crashes on images a few pixels high after decimation, and
// an image that small cannot hold a readable tag; detect() returns none.
inline int MinImageSide(const AprilTagDetectorParams& params) {
  return static_cast<int>(std::ceil(16.0 * std::max(1.0, params.quad_decimate)));
}

struct TagDetection {
  int id = 0;
  std::string family;
  int hamming = 0;               // bits corrected
  double decision_margin = 0.0;  // libapriltag's decoding confidence (higher is better)
  // Pixels of the image given to detect(), OpenCV convention (centre of pixel
  // (u, v) at integer (u, v)); libapriltag's corner order (see above).
  std::array<Eigen::Vector2d, 4> corners;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  // The corners were refined by the pattern alignment (refine_corners).
  bool corners_refined = false;
};

class AprilTagDetector {
 public:
  // Throws std::invalid_argument holding the validation messages.
  explicit AprilTagDetector(const AprilTagDetectorParams& params);
  ~AprilTagDetector();
  AprilTagDetector(const AprilTagDetector&) = delete;
  AprilTagDetector& operator=(const AprilTagDetector&) = delete;
  AprilTagDetector(AprilTagDetector&&) noexcept;
  AprilTagDetector& operator=(AprilTagDetector&&) noexcept;

  // `gray8` must be CV_8UC1 (throws std::invalid_argument otherwise); it is
  // borrowed, not copied (any row stride), and never modified (libapriltag
  // 3.3 blurs its input in place when quad_decimate is 1 and quad_sigma is
  // not 0: the wrapper hands it a copy then). Detections passing the hamming and
  // margin filters, sorted by (family, id) (ties: by centre u, then v).
  std::vector<TagDetection> detect(const cv::Mat& gray8);

  const AprilTagDetectorParams& params() const;

  // The lens of the camera whose images detect() gets, for the corner
  // refinement (which aligns the pattern in undistorted coordinates).
  // Without one, images are taken as undistorted (rectified). Throws
  // std::invalid_argument for an invalid calibration.
  void setCalibration(const CameraCalibration& calibration);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tag_amcl
