#include "tag_amcl/features/landmark_reweighter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"
#include "tag_amcl/features/point_landmark.h"
#include "tag_amcl/filter/pose_estimate.h"

namespace tag_amcl {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string JoinErrors(const std::vector<std::string>& errors) {
  std::string all;
  for (const std::string& e : errors) all += (all.empty() ? "" : "; ") + e;
  return all;
}

}  // namespace

std::vector<std::string> ValidateLandmarkReweighterParams(const LandmarkReweighterParams& p) {
  std::vector<std::string> errors = ValidateLandmarkExtractorParams(p.extractor);
  for (const std::string& e : ValidateLandmarkWeightingParams(p.weighting, "weighting.")) errors.push_back(e);
  for (const std::string& e : ValidateMainDirectionParams(p.main_direction, "main_direction.")) {
    errors.push_back(e);
  }
  RequireAtLeastZero("", "max_frame_age", p.max_frame_age, &errors);
  RequireAtLeastZero("", "heading_sigma", p.heading_sigma, &errors);
  RequirePositive("", "heading_max_sigma_xy", p.heading_max_sigma_xy, &errors);
  RequirePositive("", "heading_max_sigma_yaw", p.heading_max_sigma_yaw, &errors);
  RequirePositive("", "heading_gate", p.heading_gate, &errors);
  if (p.heading_gate > 0.0 && !(p.heading_gate <= p.main_direction.max_offset)) {
    errors.push_back("heading_gate (" + FormatNumber(p.heading_gate) + ") must be <= main_direction.max_offset (" +
                     FormatNumber(p.main_direction.max_offset) + ")");
  }
  if (!(p.heading_max_second_peak >= 0.0 && p.heading_max_second_peak <= 1.0)) {
    errors.push_back("heading_max_second_peak (" + FormatNumber(p.heading_max_second_peak) + ") must be in [0, 1]");
  }
  if (!(p.heading_min_map_clarity >= 0.0 && p.heading_min_map_clarity <= 1.0)) {
    errors.push_back("heading_min_map_clarity (" + FormatNumber(p.heading_min_map_clarity) + ") must be in [0, 1]");
  }
  if (!(p.heading_mix > 0.0 && p.heading_mix <= 0.5)) {
    errors.push_back("heading_mix (" + FormatNumber(p.heading_mix) +
                     ") must be in (0, 0.5]: a hint nudges part of the set, never replaces its yaw");
  }
  if (p.heading_stand_down_after < 1) {
    errors.push_back("heading_stand_down_after (" + FormatNumber(p.heading_stand_down_after) + ") must be >= 1");
  }
  if (p.heading_stand_down_updates < 0) {
    errors.push_back("heading_stand_down_updates (" + FormatNumber(p.heading_stand_down_updates) + ") must be >= 0");
  }
  if (p.heading_sigma > 0.0 && !(p.heading_sigma <= p.main_direction.max_offset)) {
    errors.push_back("heading_sigma (" + FormatNumber(p.heading_sigma) + ") must be <= main_direction.max_offset (" +
                     FormatNumber(p.main_direction.max_offset) + ")");
  }
  return errors;
}

LandmarkReweighter::LandmarkReweighter(const LandmarkReweighterParams& params, std::shared_ptr<const FeatureMap> map,
                                       std::string name)
    : params_(params),
      name_(std::move(name)),
      map_([&] {
        const std::vector<std::string> errors = ValidateLandmarkReweighterParams(params);
        if (!errors.empty()) throw std::invalid_argument(JoinErrors(errors));
        if (!map) throw std::invalid_argument("landmark reweighter: no feature map");
        return std::move(map);
      }()),
      extractor_(params.extractor),
      weighting_(params.weighting, *map_),
      main_direction_(params.main_direction, *map_) {}

void LandmarkReweighter::setOmniCamera(const OmniCameraCalibration& calibration, const Pose2& omnicam_in_base) {
  const std::vector<std::string> errors = ValidateOmniCameraCalibration(calibration);
  if (!errors.empty()) throw std::invalid_argument("omnicamera calibration: " + JoinErrors(errors));
  if (!omnicam_in_base.isFinite()) throw std::invalid_argument("omnicamera mount is not finite");
  edge_detector_ = std::make_unique<VerticalEdgeDetector>(params_.extractor.edges, OmniCameraModel(calibration),
                                                          omnicam_in_base);
  has_frame_ = false;
  frame_edges_.clear();
}

bool LandmarkReweighter::detectEdges(const cv::Mat& image, std::vector<VerticalEdgeBearing>* edges) {
  edges->clear();
  if (!edge_detector_ || !params_.use_omnicam || image.empty()) return false;
  const Clock::time_point start = Clock::now();
  edge_detector_->detect(image, edges);
  stats_.frame_ms = MillisecondsSince(start);
  stats_.frame_ms_total += stats_.frame_ms;
  ++stats_.frames_detected;
  return true;
}

void LandmarkReweighter::setOmniEdges(const std::vector<VerticalEdgeBearing>& edges, double stamp,
                                      const Pose2* odom_at_stamp) {
  if (!edge_detector_ || !params_.use_omnicam) return;
  if (&edges != &frame_edges_) frame_edges_ = edges;
  frame_stamp_ = stamp;
  has_frame_ = true;
  frame_has_odom_ = odom_at_stamp != nullptr;
  if (odom_at_stamp) frame_odom_ = *odom_at_stamp;
}

void LandmarkReweighter::setOmniFrame(const cv::Mat& image, double stamp, const Pose2* odom_at_stamp) {
  if (!edge_detector_ || !params_.use_omnicam || image.empty()) return;
  detectEdges(image, &detected_edges_);  // a throw keeps the previous frame
  frame_edges_.swap(detected_edges_);
  setOmniEdges(frame_edges_, stamp, odom_at_stamp);
}

void LandmarkReweighter::observe(const ReweightContext& context) {
  if (observed_ && observed_scan_ == context.scan && observed_stamp_ == context.stamp) return;
  observed_ = true;
  observed_scan_ = context.scan;
  observed_stamp_ = context.stamp;

  const Clock::time_point start = Clock::now();
  stats_.stamp = context.stamp;
  stats_.frame_used = false;
  stats_.frame_age = has_frame_ ? context.stamp - frame_stamp_ : -1.0;
  stats_.reweighted = false;
  stats_.heading_valid = false;
  stats_.heading_offered = false;
  stats_.heading_offset = 0.0;
  stats_.heading_confidence = 0.0;
  stats_.features_used = 0;
  stats_.weight_ms = 0.0;
  stats_.heading_ms = 0.0;

  observation_.clear();
  if (context.scan) extractor_.extract(*context.scan, nullptr, &observation_);  // lines
  const bool frame_fresh = edge_detector_ && params_.use_omnicam && has_frame_ &&
                           std::fabs(context.stamp - frame_stamp_) <= params_.max_frame_age;
  if (frame_fresh && context.scan) {
    // The frame's bearings in base_link at the scan's time: camera position
    // and bearing axes of the frame's time moved by the odometry between.
    Pose2 frame_in_scan;  // base at the frame's time, in base at the scan's time
    if (frame_has_odom_) frame_in_scan = context.odom_pose.inverse() * frame_odom_;
    double camera_x, camera_y;
    frame_in_scan.transformPoint(edge_detector_->cameraX(), edge_detector_->cameraY(), &camera_x, &camera_y);
    observation_.edges = frame_edges_;
    for (VerticalEdgeBearing& e : observation_.edges) e.azimuth = NormalizeAngle(e.azimuth + frame_in_scan.yaw);
    IntersectEdgesWithLines(observation_.edges, camera_x, camera_y, observation_.lines,
                            params_.extractor.points, &observation_.points, &extractor_.lastPoints());
    stats_.frame_used = true;
  }
  stats_.lines = static_cast<int>(observation_.lines.size());
  stats_.edges = static_cast<int>(observation_.edges.size());
  stats_.points = static_cast<int>(observation_.points.size());
  stats_.extract_ms = MillisecondsSince(start);
}

bool LandmarkReweighter::headingHint(const ReweightContext& context, const ParticleSet& particles,
                                     HeadingHint* hint) {
  stats_.heading_refusal = HeadingRefusal::kDisabled;
  if (!params_.heading_correction || !context.has_estimate || particles.empty() || !context.scan) return false;
  observe(context);
  const Clock::time_point start = Clock::now();
  const HeadingCorrection h = main_direction_.estimate(observation_.lines, context.estimate);
  stats_.heading_estimate = context.estimate;
  stats_.heading_valid = h.valid;
  stats_.heading_offset = h.offset;
  stats_.heading_confidence = h.confidence;
  stats_.heading_second_peak = h.second_peak;
  stats_.heading_map_clarity = h.map_clarity;
  stats_.heading_scan_length = h.scan_length;
  HeadingRefusal refusal = HeadingRefusal::kNone;
  // Each gate in turn (issue 13): a heading only when it is unambiguous, the
  // map's direction is clear, it agrees with the laser's estimate, and it
  // has not kept disagreeing lately.
  if (!h.valid) {
    refusal = HeadingRefusal::kInvalid;
  } else if (h.second_peak > params_.heading_max_second_peak) {
    refusal = HeadingRefusal::kAmbiguous;
  } else if (h.map_clarity < params_.heading_min_map_clarity) {
    refusal = HeadingRefusal::kMapUnclear;
  } else if (std::fabs(h.offset) > params_.heading_gate) {
    refusal = HeadingRefusal::kDisagrees;
    ++stats_.heading_disagreements;
    if (++disagree_run_ >= params_.heading_stand_down_after) {
      disagree_run_ = 0;
      stand_down_left_ = params_.heading_stand_down_updates;
      ++stats_.heading_stand_downs;
    }
  } else {
    disagree_run_ = 0;
  }
  if (stand_down_left_ > 0) {
    --stand_down_left_;
    if (refusal == HeadingRefusal::kNone) refusal = HeadingRefusal::kStandingDown;
  }
  if (refusal == HeadingRefusal::kNone) {
    // The correlation was taken around one position and heading: only a
    // concentrated set has them. And a hint only ever tightens the yaw
    // spread: a set already narrower than heading_sigma (the laser model
    // tracking well) keeps its own.
    const ParticleSpread spread = ComputeSpread(particles);
    if (!(spread.sigma_x <= params_.heading_max_sigma_xy && spread.sigma_y <= params_.heading_max_sigma_xy &&
          spread.sigma_yaw <= params_.heading_max_sigma_yaw && spread.sigma_yaw > params_.heading_sigma)) {
      refusal = HeadingRefusal::kSpread;
    }
  }
  const bool offered = refusal == HeadingRefusal::kNone;
  if (offered) {
    hint->yaw = NormalizeAngle(context.estimate.yaw + h.offset);
    hint->sigma = params_.heading_sigma;
    hint->fraction = params_.heading_mix;
    ++stats_.heading_hints;
  }
  stats_.heading_refusal = refusal;
  stats_.heading_offered = offered;
  stats_.heading_ms = MillisecondsSince(start);
  return offered;
}

bool LandmarkReweighter::reweight(const ReweightContext& context, ParticleSet* particles) {
  ++stats_.updates;
  if (!context.scan || particles->empty()) return false;
  observe(context);
  const Clock::time_point start = Clock::now();
  const bool reweighted = weighting_.reweight(observation_, particles, &stats_.features_used);
  stats_.reweighted = reweighted;
  if (reweighted) ++stats_.reweighted_updates;
  stats_.weight_ms = MillisecondsSince(start);
  return reweighted;
}

}  // namespace tag_amcl
