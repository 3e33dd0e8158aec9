#include "tag_amcl/features/landmark_extractor.h"
#include "tag_amcl/common/validation.h"

#include <stdexcept>

namespace tag_amcl {

std::vector<std::string> ValidateLandmarkExtractorParams(const LandmarkExtractorParams& params) {
  std::vector<std::string> errors = ValidateHoughLineExtractorParams(params.lines, "lines.");
  for (const std::string& e : ValidateVerticalEdgeDetectorParams(params.edges, "edges.")) errors.push_back(e);
  for (const std::string& e : ValidatePointLandmarkParams(params.points, "points.")) errors.push_back(e);
  return errors;
}

LandmarkExtractor::LandmarkExtractor(const LandmarkExtractorParams& params, const OmniCameraModel* model,
                                     const Pose2& omnicam_in_base)
    : params_(params), line_extractor_(params.lines) {
  const std::vector<std::string> errors = ValidateLandmarkExtractorParams(params);
  ThrowIfInvalid("", errors);
  if (model) edge_detector_ = std::make_unique<VerticalEdgeDetector>(params.edges, *model, omnicam_in_base);
}

void LandmarkExtractor::extract(const LaserScan& scan, const cv::Mat* image, LandmarkObservation* observation) {
  observation->clear();
  ScanToLinePoints(scan, params_.scan, &points_);
  line_extractor_.extract(points_, &observation->lines);
  if (!edge_detector_ || !image || image->empty()) return;
  VerticalEdgeDetector& detector = *edge_detector_;
  detector.detect(*image, &observation->edges);
  IntersectEdgesWithLines(observation->edges, detector.cameraX(), detector.cameraY(), observation->lines,
                          params_.points, &observation->points, &points_);
}

}  // namespace tag_amcl
