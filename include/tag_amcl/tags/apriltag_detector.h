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

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace tag_amcl {

struct AprilTagDetectorParams {
  // Tag family: any of KnownTagFamilies() (tag_map.h).
  std::string family = "tag36h11";
  // Quads are searched on an image decimated by this factor (libapriltag's
  // quad_decimate, >= 1): faster, fewer far tags; decoding and refinement use
  // the full image.
  double quad_decimate = 2.0;
  // Gaussian blur (sigma, pixels) before quad search; 0 = none, < 0 sharpens
  // (libapriltag's quad_sigma).
  double quad_sigma = 0.0;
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
};

// Messages naming the field, the value and the rule; empty when valid.
std::vector<std::string> ValidateAprilTagDetectorParams(const AprilTagDetectorParams& params);

struct TagDetection {
  int id = 0;
  std::string family;
  int hamming = 0;               // bits corrected
  double decision_margin = 0.0;  // libapriltag's decoding confidence (higher is better)
  // Pixels of the image given to detect(), OpenCV convention (centre of pixel
  // (u, v) at integer (u, v)); libapriltag's corner order (see above).
  std::array<Eigen::Vector2d, 4> corners;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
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
  // borrowed, not copied (any row stride). Detections passing the hamming and
  // margin filters, sorted by (family, id) (ties: by centre u, then v).
  std::vector<TagDetection> detect(const cv::Mat& gray8);

  const AprilTagDetectorParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tag_amcl
