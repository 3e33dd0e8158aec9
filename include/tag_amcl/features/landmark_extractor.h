#pragma once
// The whole feature pipeline of one update, as a plugin calls it: laser scan
// -> points -> Hough + regression lines; omnicamera image -> vertical edge
// bearings; bearings met with the lines -> point landmarks. Keeps its
// scratch storage between calls.

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tag_amcl/features/hough_line_extractor.h"
#include "tag_amcl/features/landmark_observation.h"
#include "tag_amcl/features/line_point_set.h"
#include "tag_amcl/features/point_landmark.h"
#include "tag_amcl/features/vertical_edge_detector.h"
#include "tag_amcl/filter/laser_scan.h"

namespace tag_amcl {

struct LandmarkExtractorParams {
  ScanPointParams scan;
  HoughLineExtractorParams lines;
  VerticalEdgeDetectorParams edges;
  PointLandmarkParams points;
};

std::vector<std::string> ValidateLandmarkExtractorParams(const LandmarkExtractorParams& params);

class LandmarkExtractor {
 public:
  // Without a camera (model == nullptr) only lines are extracted. Throws
  // std::invalid_argument on bad parameters.
  LandmarkExtractor(const LandmarkExtractorParams& params, const OmniCameraModel* model = nullptr,
                    const Pose2& omnicam_in_base = Pose2());

  // `image` may be nullptr or empty (no frame this update): lines only.
  void extract(const LaserScan& scan, const cv::Mat* image, LandmarkObservation* observation);

  bool hasCamera() const { return edge_detector_ != nullptr; }
  const LinePointSet& lastPoints() const { return points_; }

 private:
  const LandmarkExtractorParams params_;
  HoughLineExtractor line_extractor_;
  std::unique_ptr<VerticalEdgeDetector> edge_detector_;  // null without a camera
  LinePointSet points_;
};

}  // namespace tag_amcl
