#include "tag_amcl/tags/tag_frame_localizer.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"
#include "tag_amcl/tags/multi_tag_solver.h"

namespace tag_amcl {

std::vector<std::string> ValidateTagFrameLocalizerParams(const TagFrameLocalizerParams& params) {
  std::vector<std::string> errors;
  AprilTagDetectorParams detector = params.detector;
  detector.family = "tag36h11";  // the family comes from the tag map
  errors = ValidateAprilTagDetectorParams(detector);
  for (const std::string& e : ValidateTagSolverParams(params.solver)) errors.push_back(e);
  if (!(params.max_reprojection_error > 0.0) || !std::isfinite(params.max_reprojection_error)) {
    errors.push_back("max_reprojection_error (" + FormatNumber(params.max_reprojection_error) +
                     ") must be > 0 px");
  }
  return errors;
}

TagFrameLocalizer::TagFrameLocalizer(TagMap tag_map, const TagFrameLocalizerParams& params,
                                     const CameraCalibration& calibration)
    : tag_map_(std::move(tag_map)), params_(params) {
  ThrowIfInvalid("", ValidateTagFrameLocalizerParams(params_));
  if (tag_map_.empty()) throw std::invalid_argument("the tag map has no tags");
  for (const TagMapEntry& entry : tag_map_.entries()) {
    if (detectors_.count(entry.family)) continue;
    AprilTagDetectorParams detector = params_.detector;
    detector.family = entry.family;
    detectors_.emplace(entry.family, AprilTagDetector(detector));
  }
  setCalibration(calibration);
}

void TagFrameLocalizer::setCalibration(const CameraCalibration& calibration) {
  estimator_ = std::make_unique<TagPoseEstimator>(calibration);
  for (auto& [family, detector] : detectors_) detector.setCalibration(calibration);
}

void TagFrameLocalizer::measure(TagRecord* record,
                                const Eigen::Isometry3d& camera_optical_in_base) const {
  const TagDetection& d = record->detection;
  const TagMapEntry* entry = tag_map_.find(d.id, d.family);
  record->known = entry != nullptr;
  if (!entry) {
    record->reason = "not in the tag map";
    return;
  }
  record->station = entry->station;
  std::string why_not;
  if (!estimator_->estimate(d, entry->size, &record->tag_in_camera, &record->reprojection_error,
                            &why_not)) {
    record->reason = "no pose: " + why_not;
    return;
  }
  if (record->reprojection_error > params_.max_reprojection_error) {
    record->reason = "reprojection error " + FormatNumber(record->reprojection_error) +
                     " px > max_reprojection_error " +
                     FormatNumber(params_.max_reprojection_error) + " px";
    return;
  }
  record->measured = true;
  record->tag_in_base = camera_optical_in_base * record->tag_in_camera;
  record->observation = ObserveTagInBase(d, record->tag_in_camera, camera_optical_in_base);
  record->position_sigma =
      params_.solver.positionSigma(record->observation.range(), record->observation.incidence);
}

TagFrameResult TagFrameLocalizer::process(const cv::Mat& gray8,
                                          const Eigen::Isometry3d& camera_optical_in_base) {
  TagFrameResult result;
  for (auto& [family, detector] : detectors_) {
    for (const TagDetection& d : detector.detect(gray8)) {
      TagRecord record;
      record.detection = d;
      result.tags.push_back(record);
    }
  }
  std::vector<TagObservation> observations;
  for (TagRecord& record : result.tags) {
    measure(&record, camera_optical_in_base);
    if (record.measured) observations.push_back(record.observation);
  }
  measureStations(&result);

  const size_t known_measured = observations.size();
  if (known_measured >= 2) {
    result.solver = known_measured == 2 ? "dual" : "multi";
    result.solution = SolveMultiTag(observations, tag_map_, params_.solver, rng_);
  } else {
    result.solution = TagPoseSolution::Refuse(
        std::to_string(known_measured) +
        " known tag(s) measured in this frame: the positions of at least two are needed");
  }

  const TagPoseSolution& s = result.solution;
  const std::set<int> used(s.used_ids.begin(), s.used_ids.end());
  for (TagRecord& record : result.tags) {
    if (!record.measured) continue;
    if (s.ok && used.count(record.detection.id)) {
      record.used = true;
      continue;
    }
    if (!s.ok) {
      record.reason = s.why_not;
      continue;
    }
    // Known and measured but left out of a consistent solution: beyond
    // max_range (the solver never weighed it), or say how far it is from
    // where the solution puts it.
    const double range = record.observation.range();
    if (range > params_.solver.max_range) {
      record.reason = "at range " + FormatNumber(range) + " m, beyond max_range (" +
                      FormatNumber(params_.solver.max_range) + " m)";
      continue;
    }
    const TagMapEntry* entry = tag_map_.find(record.detection.id, record.detection.family);
    const Eigen::Vector2d& p = record.observation.position_in_base;
    Eigen::Vector2d predicted;
    s.base_in_map.transformPoint(p.x(), p.y(), &predicted.x(), &predicted.y());
    const double residual = (predicted - Eigen::Vector2d(entry->x, entry->y)).norm();
    record.reason = "inconsistent with the other tags: " + FormatNumber(residual) +
                    " m from its map position (inlier_distance " +
                    FormatNumber(params_.solver.inlier_distance) + " m)";
  }
  return result;
}

void TagFrameLocalizer::measureStations(TagFrameResult* result) const {
  std::map<std::string, std::vector<const TagRecord*>> by_station;
  for (const TagRecord& record : result->tags) {
    if (record.measured && !record.station.empty()) by_station[record.station].push_back(&record);
  }
  for (auto& [station, records] : by_station) {
    if (records.size() < 2) continue;
    std::sort(records.begin(), records.end(), [](const TagRecord* a, const TagRecord* b) {
      return a->detection.id < b->detection.id;
    });
    StationSighting sighting;
    std::string why_not;
    if (MeasureStationPose(records[0]->observation, records[0]->position_sigma,
                           records[1]->observation, records[1]->position_sigma, &sighting, &why_not)) {
      sighting.station = station;
      result->stations.push_back(sighting);
    }
  }
}

}  // namespace tag_amcl
