#include "tag_amcl/features/feature_map_recording.h"

namespace tag_amcl {

FeatureMapRecording::FeatureMapRecording(const FeatureMapRecorderParams& recorder,
                                         const ScanPointParams& scan_points)
    : recorder_(recorder), scan_points_(scan_points) {}

bool FeatureMapRecording::add(const Localizer& localizer, const ScanUpdate& update, const Pose2& odom_pose,
                              const LaserScan& scan, const std::vector<PointLandmark>& landmarks_in_base) {
  if (!update.filter_updated || localizer.state() != LocalizationState::kTracking || !localizer.hasEstimate()) {
    return false;
  }
  ScanToLinePoints(scan, scan_points_, &points_);
  recorder_.add(localizer.poseAt(odom_pose), points_, landmarks_in_base);
  return true;
}

}  // namespace tag_amcl
