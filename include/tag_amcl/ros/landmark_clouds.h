#pragma once
// What the landmark plugin saw in the last update, for rviz
// (~<name>/lines, ~<name>/points): the scan's line segments and the point
// landmarks (omnicamera edges met with those lines), placed in the map
// frame at the filter's estimate. Built only while subscribed, with
// sensor_msgs' iterators (as ScanFitCloud: no PCL).

#include <sensor_msgs/PointCloud2.h>

#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/features/line_segment.h"
#include "tag_amcl/features/point_landmark.h"

namespace tag_amcl {

// Spacing of the points drawn along a line (m), and their height above the
// map, over the scan-fit cloud (so both show in rviz).
constexpr double kLineCloudSpacing = 0.05;
constexpr float kLandmarkCloudHeight = 0.1f;

// Fields x, y, z, line (the segment's index, float32), length (m): each
// segment drawn as points every kLineCloudSpacing from start to end.
sensor_msgs::PointCloud2 LineCloud(const std::vector<LineSegment>& lines_in_base, const Pose2& base_in_map,
                                   const std::string& frame_id, const ros::Time& stamp);

// Fields x, y, z, sigma (m: the square root of the larger eigenvalue of the
// point's covariance, i.e. its 1-sigma error along its worst direction).
sensor_msgs::PointCloud2 PointLandmarkCloud(const std::vector<PointLandmark>& points_in_base,
                                            const Pose2& base_in_map, const std::string& frame_id,
                                            const ros::Time& stamp);

}  // namespace tag_amcl
