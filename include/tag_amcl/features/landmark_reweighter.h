#pragma once
// The Siemiątkowska landmark measurement model as a ParticleReweighter
// (filter/particle_reweighter.h): the core of the tag_amcl/LandmarkMeasurementModel
// plugin and of `tag_amcl_sim_run --landmarks`. reweight() multiplies eq. 3
// over the scan's laser lines and point landmarks into the weights;
// headingHint() offers the walls' main-direction heading (Fig. 7-8) only
// while the set is concentrated, the gates below pass and the hint would
// narrow the set's yaw spread, never widen it. Features are extracted once
// per scan, shared by both calls; a frame's vertical edges are detected when
// it arrives (setOmniFrame / detectEdges), never inside an update.
//
// Frames: features in base_link at the scan's time; a frame's bearings are
// moved there by the odometry at its stamp (used as they are when it is
// unknown); a frame further than max_frame_age from the scan is not used
// (lines only). Not thread-safe: one caller at a time (in the node, its
// one spinner thread).
// docs/features.md says how each step works and why.

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tag_amcl/features/feature_map.h"
#include "tag_amcl/features/landmark_extractor.h"
#include "tag_amcl/features/landmark_observation.h"
#include "tag_amcl/features/landmark_weighting.h"
#include "tag_amcl/features/main_direction.h"
#include "tag_amcl/features/vertical_edge_detector.h"
#include "tag_amcl/filter/particle_reweighter.h"
#include "tag_amcl/camera/omni_camera_model.h"

namespace tag_amcl {

struct LandmarkReweighterParams {
  LandmarkExtractorParams extractor;   // scan points, lines, edges, points
  LandmarkWeightingParams weighting;   // eq. 3
  MainDirectionParams main_direction;  // Fig. 7-8
  bool use_omnicam = true;      // edges and point landmarks from frames (else lines only)
  double max_frame_age = 0.25;  // s, |scan stamp - frame stamp| above this: frame not used
  // Heading correction of the motion sampling (the paper's main directions).
  bool heading_correction = true;
  double heading_sigma = 1.0 * M_PI / 180.0;  // rad, particles' yaw spread around the measured heading
  // Offered only while the set is this concentrated (the estimate is confident).
  double heading_max_sigma_xy = 0.5;                   // m, each of sigma_x, sigma_y
  double heading_max_sigma_yaw = 15.0 * M_PI / 180.0;  // rad
  // Gates (an ungated hint made the robot lost on real buildings:
  // docs/features.md, "Real buildings").
  // Offered only when |measured heading - estimate's| <= heading_gate (a
  // larger offset is a disagreement with the laser, not a correction), the
  // correlation has no second peak above heading_max_second_peak of the best
  // (the pi/2 ambiguity, clutter lines) and the map's main direction near
  // the estimate is clear (MainDirection map_clarity >= heading_min_map_clarity).
  double heading_gate = 5.0 * M_PI / 180.0;  // rad
  double heading_max_second_peak = 0.7;
  double heading_min_map_clarity = 0.5;
  // A nudge, not a replacement: this fraction of the particles (at most
  // 0.5) has its yaw drawn around the hint, the others keep the motion
  // model's; the laser model then decides between them.
  double heading_mix = 0.5;
  // Stand down: after this many valid estimates in a row that disagree
  // (beyond heading_gate), no hint for heading_stand_down_updates updates.
  int heading_stand_down_after = 3;
  int heading_stand_down_updates = 50;
};

// Why the last update gave no heading hint (LandmarkUpdateStats::heading_refusal).
enum class HeadingRefusal {
  kNone = 0,           // offered
  kDisabled,           // heading_correction false, no estimate or no scan
  kInvalid,            // the main-direction estimate is not valid (confidence, wall length, edge of the window)
  kStandingDown,       // disagreed too often lately
  kAmbiguous,          // second correlation peak too high
  kMapUnclear,         // the map's direction near the estimate is not clear
  kDisagrees,          // |offset| > heading_gate
  kSpread,             // the set is not concentrated / already narrower than heading_sigma
};

// One message per bad field, e.g. "heading_sigma (-1) must be >= 0"; the
// components' fields under "lines.", "edges.", "points.", "weighting.",
// "main_direction.".
std::vector<std::string> ValidateLandmarkReweighterParams(const LandmarkReweighterParams& params);

// What the last update did (diagnostics: the plugin's ~<name>/... topics, tools).
struct LandmarkUpdateStats {
  double stamp = 0.0;       // s, the scan's
  int updates = 0;          // updates seen since construction (reweight() calls)
  int reweighted_updates = 0;   // of which had usable features
  int heading_hints = 0;        // hints given since construction
  int lines = 0, edges = 0, points = 0;
  int features_used = 0;    // by the weighting (lines + points)
  bool frame_used = false;
  double frame_age = -1.0;  // s, scan stamp - frame stamp (-1: no frame)
  bool reweighted = false;
  bool heading_valid = false;  // the main-direction estimate (whether offered or not)
  bool heading_offered = false;
  double heading_offset = 0.0;      // rad, measured heading - estimate's
  double heading_confidence = 0.0;
  double heading_second_peak = 0.0;  // MainDirection second_peak
  double heading_map_clarity = 0.0;  // MainDirection map_clarity
  double heading_scan_length = 0.0;  // m
  HeadingRefusal heading_refusal = HeadingRefusal::kDisabled;
  int heading_disagreements = 0;     // valid estimates beyond the gate since construction
  int heading_stand_downs = 0;       // times it stood down since construction
  // The pose the heading was measured around (the filter's estimate before the update).
  Pose2 heading_estimate;
  double extract_ms = 0.0;  // wall time: extraction (scan lines + points), weighting, heading
  double weight_ms = 0.0;
  double heading_ms = 0.0;
  // Frames (not part of any update): edge detection when a frame arrives.
  int frames_detected = 0;      // frames whose edges were detected since construction
  double frame_ms = 0.0;        // wall time of the last one's detection
  double frame_ms_total = 0.0;  // of all of them
};

class LandmarkReweighter : public ParticleReweighter {
 public:
  // `map` is shared (kept). Throws std::invalid_argument with every
  // validation message.
  LandmarkReweighter(const LandmarkReweighterParams& params, std::shared_ptr<const FeatureMap> map,
                     std::string name = "landmarks");

  // The omnicamera (needed for edges and points): its calibration and the
  // mirror's focus in base_link (axis vertical). Throws std::invalid_argument
  // for a bad calibration or a band without pixels. May be called once the
  // mount is known (a plugin that waits for tf). Forgets the frame given
  // before (its bearings came from the previous camera).
  void setOmniCamera(const OmniCameraCalibration& calibration, const Pose2& omnicam_in_base);
  bool hasOmniCamera() const { return edge_detector_ != nullptr; }

  // The latest frame (mono8 or bgr8 of the calibrated size): its vertical
  // edges are detected now (detectEdges) and kept with its stamp, the image
  // is not. odom_at_stamp: base_link in odom at the frame's stamp, to move
  // its bearings to the scan's time; nullptr when unknown. Ignored without a
  // camera or with use_omnicam false. Same as detectEdges + setOmniEdges.
  void setOmniFrame(const cv::Mat& image, double stamp, const Pose2* odom_at_stamp = nullptr);

  // The two halves of setOmniFrame, for a caller that detects when a frame
  // arrives but knows its odometry only later (the plugin: tf at the
  // frame's stamp). detectEdges: the frame's bearings (base_link axes at
  // the frame's time), timed into lastUpdate().frame_ms; false (edges
  // cleared) without a camera, with use_omnicam false or an empty image.
  // Throws std::invalid_argument for an image of another size or type.
  bool detectEdges(const cv::Mat& image, std::vector<VerticalEdgeBearing>* edges);
  // The latest frame's bearings (from detectEdges), with its stamp and odometry.
  void setOmniEdges(const std::vector<VerticalEdgeBearing>& edges, double stamp,
                    const Pose2* odom_at_stamp = nullptr);

  bool headingHint(const ReweightContext& context, const ParticleSet& particles, HeadingHint* hint) override;
  bool reweight(const ReweightContext& context, ParticleSet* particles) override;
  std::string name() const override { return name_; }

  const LandmarkReweighterParams& params() const { return params_; }
  const FeatureMap& featureMap() const { return *map_; }
  const LandmarkUpdateStats& lastUpdate() const { return stats_; }
  // The features of the last scan seen (base_link at the scan's time).
  const LandmarkObservation& lastObservation() const { return observation_; }
  // The last reweight()'s features at one pose: their log-likelihood and
  // what each was associated with (tools, diagnostics).
  double explain(const Pose2& base_in_map, std::vector<FeatureAssociation>* associations) const {
    return weighting_.logLikelihood(base_in_map, associations);
  }
  // Of the last reweight(): the scan lines' direction ratio (weighting.degenerate_ratio).
  double lastDirectionRatio() const { return weighting_.lastDirectionRatio(); }
  bool lastDegenerate() const { return weighting_.lastDegenerate(); }

 private:
  // Extracts the features of context's scan unless already done for it.
  void observe(const ReweightContext& context);

  const LandmarkReweighterParams params_;
  const std::string name_;
  const std::shared_ptr<const FeatureMap> map_;  // before the members that reference it
  LandmarkExtractor extractor_;                  // lines (the camera path is done here, see above)
  LandmarkWeighting weighting_;
  MainDirectionEstimator main_direction_;
  std::unique_ptr<VerticalEdgeDetector> edge_detector_;

  // The latest frame: its bearings, stamp and odometry.
  double frame_stamp_ = 0.0;
  bool has_frame_ = false;
  bool frame_has_odom_ = false;
  Pose2 frame_odom_;
  std::vector<VerticalEdgeBearing> frame_edges_;
  std::vector<VerticalEdgeBearing> detected_edges_;  // setOmniFrame's scratch

  // The scan observe() last ran on.
  const LaserScan* observed_scan_ = nullptr;
  double observed_stamp_ = 0.0;
  bool observed_ = false;
  LandmarkObservation observation_;
  LandmarkUpdateStats stats_;
  int disagree_run_ = 0;      // valid estimates in a row beyond the gate
  int stand_down_left_ = 0;   // updates left without hints
};

}  // namespace tag_amcl
