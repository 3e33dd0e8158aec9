#pragma once
// Recording a feature map while localizing: the one policy the offline bag
// runner and the simulated run share. At a scan that updated the filter while
// the localizer TRACKS (only then is its estimate trusted to place what was
// measured), the scan's points (ScanToLinePoints) and the point landmarks
// measured at that scan go to a FeatureMapRecorder, placed by the estimate at
// the scan's odometry. Other scans record nothing.

#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/features/feature_map_recorder.h"
#include "tag_amcl/features/line_point_set.h"
#include "tag_amcl/features/point_landmark.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/filter/localizer.h"

namespace tag_amcl {

class FeatureMapRecording {
 public:
  // Throws std::invalid_argument for bad recorder parameters.
  FeatureMapRecording(const FeatureMapRecorderParams& recorder, const ScanPointParams& scan_points);

  // After `localizer` processed `scan` at `odom_pose` with `update`; true
  // when it was recorded.
  bool add(const Localizer& localizer, const ScanUpdate& update, const Pose2& odom_pose, const LaserScan& scan,
           const std::vector<PointLandmark>& landmarks_in_base);

  const FeatureMapRecorder& recorder() const { return recorder_; }

 private:
  FeatureMapRecorder recorder_;
  ScanPointParams scan_points_;
  LinePointSet points_;  // scratch: the scan's points in base_link
};

}  // namespace tag_amcl
