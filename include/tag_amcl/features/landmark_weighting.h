#pragma once
// Particle weights from landmark features (Siemiątkowska §5, eq. 3): for
// each particle, every measured feature is compared with the map feature it
// is associated with, and the weight is the product of Gaussians of the
// parameter differences, computed here as a sum of log-densities.
//
// Prediction: a map line (alpha_k, c_k) seen from the particle's pose
// (x, y, theta) has, in base_link, alpha = alpha_k - theta and
// c = c_k - x cos(alpha_k) - y sin(alpha_k); a map point q is at
// R(theta)^T (q - t). The difference to the measured feature is judged in
// base_link, where the measured covariance is known, with the map's own
// uncertainty (sigma_alpha, sigma_c, sigma_point) added.
//
// Association: the map feature with the smallest Mahalanobis distance among
// the candidates of the feature grid's cell (and its neighbourhood) where
// the particle puts the measured feature: the measured segment's midpoint
// for a line, the point itself for a point landmark. Lines are oriented, so
// a wall is never matched with the back of another.
//
// Two deliberate departures from eq. 3 as printed:
// - the exponent is -delta^2 / (2 sigma^2), the normal density whose
//   normaliser 1 / (sigma sqrt(2 pi)) the paper writes; the printed
//   -delta^2 / sigma^2 is a density of variance sigma^2 / 2 with the wrong
//   normaliser;
// - a line's two parameters are one 2-D Gaussian with their covariance
//   (cov(alpha, c) != 0 when the wall's centre is off the foot of the
//   normal); with cov = 0 it is exactly the paper's product of two factors.
// A feature with no map feature within the gate scores as if it lay on the
// gate (chi-square value gate_chi2): a robust cap, so one unexplained
// feature (a person, a cupboard not in the map) lowers all particles alike
// instead of zeroing the right one.

#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/features/feature_map.h"
#include "tag_amcl/features/landmark_observation.h"
#include "tag_amcl/filter/particle_set.h"

namespace tag_amcl {

struct LandmarkWeightingParams {
  // Map and model uncertainty, added to each measured feature's own
  // covariance (the regression's, which alone is far too confident: mm).
  double sigma_alpha = 1.5 * M_PI / 180.0;  // rad
  double sigma_c = 0.05;                    // m
  double sigma_point = 0.10;                // m, per axis
  // Mahalanobis distance^2 beyond which a map feature does not explain a
  // measured one (chi-square, 2 dof: 9.21 = 99 %).
  double gate_chi2 = 9.21;
  // Exponents on the line and point factors (< 1 when they are not
  // independent of the laser model the filter also applies).
  double line_weight = 1.0;
  double point_weight = 1.0;
  // Lines where the laser model is weak. The lines come from the
  // same beams the likelihood field scores: multiplying both as if
  // independent counts that evidence twice. Where the scan's lines all run
  // one way (a corridor: the smaller eigenvalue of sum length n n^T over the
  // used lines below degenerate_ratio times the larger) the likelihood field
  // is weak along the corridor and strong across it; a line then gets the
  // exponent line_weight + (degenerate_line_weight - line_weight) (n . e)^2,
  // e the weak direction: the lines across the corridor (an end wall, a
  // recess) count with degenerate_line_weight, the walls along it with
  // line_weight. degenerate_ratio 0: never (every line line_weight).
  double degenerate_ratio = 0.0;
  double degenerate_line_weight = 1.0;
  double min_line_length = 0.5;  // m, shorter measured lines are not used
  int max_lines = 16;            // longest lines used per update
  int max_points = 16;           // most confident points used per update
};

std::vector<std::string> ValidateLandmarkWeightingParams(const LandmarkWeightingParams& params,
                                                         const std::string& prefix = "weighting.");

// How one measured feature was explained at one pose (for tests and tools).
struct FeatureAssociation {
  bool is_line = true;
  int measured = -1;    // index into the observation's lines / points
  int map_feature = -1; // index into the map's lines / points; -1: none within the gate
  double mahalanobis2 = 0.0;  // of the association (gate_chi2 when none)
  double log_likelihood = 0.0;  // its contribution, weight exponent applied
};

class LandmarkWeighting {
 public:
  // `map` must outlive the object. Throws std::invalid_argument on bad parameters.
  LandmarkWeighting(const LandmarkWeightingParams& params, const FeatureMap& map);

  // Chooses the features used and precomputes their inverse covariances.
  // Returns the number of features usable (0: nothing to weigh with).
  int prepare(const LandmarkObservation& observation);

  // log p(features | particle i) into log_likelihood[i] (the SensorModel
  // contract: the filter multiplies exp of it into the weights). Uses the
  // observation given to prepare(). Allocates nothing.
  void computeLogLikelihood(const ParticleSet& particles, double* log_likelihood) const;

  // prepare + computeLogLikelihood + w_i *= exp(ll_i - max ll), normalised.
  // Returns false (weights unchanged) when no feature is usable;
  // *features_used (if given): how many prepare() kept.
  bool reweight(const LandmarkObservation& observation, ParticleSet* particles, int* features_used = nullptr);

  // The same log-likelihood at one pose, with what each feature matched.
  double logLikelihood(const Pose2& base_in_map, std::vector<FeatureAssociation>* associations = nullptr) const;

  const LandmarkWeightingParams& params() const { return params_; }
  // Of the last prepare(): smaller / larger eigenvalue of the used lines'
  // sum length n n^T (1 without lines) and whether it was below degenerate_ratio.
  double lastDirectionRatio() const { return direction_ratio_; }
  bool lastDegenerate() const { return degenerate_; }

 private:
  struct PreparedLine {
    int index;
    double alpha, c;         // measured, base_link
    double mid_x, mid_y;     // measured midpoint, base_link
    double i_aa, i_ac, i_cc;  // inverse covariance
    double alpha_gate;       // |delta alpha| beyond this cannot be within the gate
    double log_norm;         // -log(2 pi sqrt(det)) * weight
    double weight;           // this line's exponent
    double length;
  };
  struct PreparedPoint {
    int index;
    double x, y;
    double i_xx, i_xy, i_yy;
    double log_norm;
  };
  // Best Mahalanobis^2 (capped at the gate) of a line / point at a pose.
  double lineMahalanobis2(const PreparedLine& m, double x, double y, double c, double s, double yaw,
                          int* best) const;
  double pointMahalanobis2(const PreparedPoint& m, double x, double y, double c, double s, int* best) const;

  const LandmarkWeightingParams params_;
  const FeatureMap& map_;
  std::vector<PreparedLine> lines_;
  std::vector<PreparedPoint> points_;
  std::vector<double> scratch_;
  std::vector<int> order_;
  double direction_ratio_ = 1.0;
  bool degenerate_ = false;
};

}  // namespace tag_amcl
