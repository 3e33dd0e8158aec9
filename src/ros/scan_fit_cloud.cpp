#include "tag_amcl/ros/scan_fit_cloud.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>

namespace tag_amcl {

sensor_msgs::PointCloud2 ScanFitCloud(const LaserScan& scan, const Pose2& base_in_map, const LikelihoodField& field,
                                      const std::string& frame_id, const ros::Time& stamp) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = frame_id;
  cloud.header.stamp = stamp;
  size_t valid = 0;
  for (const float r : scan.ranges) {
    if (std::isfinite(r) && r >= scan.range_min && r < scan.range_max) ++valid;
  }
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2Fields(4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32,
                                "z", 1, sensor_msgs::PointField::FLOAT32, "distance", 1,
                                sensor_msgs::PointField::FLOAT32);
  modifier.resize(valid);
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z"), distance(cloud, "distance");
  const Pose2 laser = base_in_map * scan.laser_in_base;
  const double c = std::cos(laser.yaw), s = std::sin(laser.yaw);
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (!(std::isfinite(r) && r >= scan.range_min && r < scan.range_max)) continue;
    const double bearing = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const double lx = r * std::cos(bearing), ly = r * std::sin(bearing);
    const double wx = laser.x + c * lx - s * ly, wy = laser.y + s * lx + c * ly;
    *x = static_cast<float>(wx);
    *y = static_cast<float>(wy);
    *z = kScanFitCloudHeight;
    *distance = static_cast<float>(field.distanceAt(wx, wy));
    ++x, ++y, ++z, ++distance;
  }
  return cloud;
}

}  // namespace tag_amcl
