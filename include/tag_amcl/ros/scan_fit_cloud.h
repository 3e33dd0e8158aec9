#pragma once
// The scan as the filter sees it, for rviz (~scan_fit): every valid reading's
// endpoint in the map frame at the estimate, with its distance to the
// nearest obstacle of the map (the likelihood field's, clipped at
// laser_likelihood_max_dist): what the kidnap monitor's scan fit measures.
// Built with sensor_msgs' own iterators: PCL's pcl_conversions would pull
// VTK and all of Boost into the node for this (benchmarks/README.md).

#include <sensor_msgs/PointCloud2.h>

#include <string>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/map/likelihood_field.h"

namespace tag_amcl {

// Drawn this high above the map (m) so that rviz shows it over the raw scan.
constexpr float kScanFitCloudHeight = 0.05f;

// Fields x, y, z, distance (float32); readings that are not finite, below
// range_min or at or beyond range_max are left out.
sensor_msgs::PointCloud2 ScanFitCloud(const LaserScan& scan, const Pose2& base_in_map, const LikelihoodField& field,
                                      const std::string& frame_id, const ros::Time& stamp);

}  // namespace tag_amcl
