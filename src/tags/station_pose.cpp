#include "tag_amcl/tags/station_pose.h"

#include <cmath>

namespace tag_amcl {

namespace {
constexpr double kMinTagSeparation = 0.01;  // m
}

bool MeasureStationPose(const TagObservation& a, double sigma_a, const TagObservation& b,
                        double sigma_b, StationSighting* sighting, std::string* why_not) {
  if (!a.position_in_base.allFinite() || !b.position_in_base.allFinite()) {
    *why_not = "a tag position is not finite";
    return false;
  }
  const Eigen::Vector2d baseline = b.position_in_base - a.position_in_base;
  const double length = baseline.norm();
  if (length < kMinTagSeparation) {
    *why_not = "the two tags coincide";
    return false;
  }
  const Eigen::Vector2d mid = 0.5 * (a.position_in_base + b.position_in_base);
  // Normal of the baseline, oriented towards base_link (the robot sees the
  // front of the machine).
  Eigen::Vector2d normal(-baseline.y() / length, baseline.x() / length);
  if (normal.dot(-mid) < 0.0) normal = -normal;
  sighting->station_in_base = Pose2(mid.x(), mid.y(), std::atan2(normal.y(), normal.x()));
  sighting->tag_ids = {a.id, b.id};
  // Midpoint of two independent isotropic points: variance (sa² + sb²) / 4
  // per axis; the baseline direction: (sa² + sb²) / length² (small angle).
  const double sum = sigma_a * sigma_a + sigma_b * sigma_b;
  sighting->covariance = Eigen::Matrix3d::Zero();
  sighting->covariance(0, 0) = sighting->covariance(1, 1) = 0.25 * sum;
  sighting->covariance(2, 2) = sum / (length * length);
  return true;
}

}  // namespace tag_amcl
