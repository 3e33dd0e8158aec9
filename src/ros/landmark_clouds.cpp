#include "tag_amcl/ros/landmark_clouds.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace tag_amcl {

namespace {

int SamplesAlong(const LineSegment& line) {
  const double length = line.length();
  if (!std::isfinite(length)) return 0;
  // Both ends drawn; capped so that a corrupt segment cannot ask for millions.
  return 1 + static_cast<int>(std::min(std::ceil(length / kLineCloudSpacing), 4000.0));
}

}  // namespace

sensor_msgs::PointCloud2 LineCloud(const std::vector<LineSegment>& lines_in_base, const Pose2& base_in_map,
                                   const std::string& frame_id, const ros::Time& stamp) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = frame_id;
  cloud.header.stamp = stamp;
  size_t total = 0;
  for (const LineSegment& line : lines_in_base) total += static_cast<size_t>(SamplesAlong(line));
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2Fields(5, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32,
                                "z", 1, sensor_msgs::PointField::FLOAT32, "line", 1, sensor_msgs::PointField::FLOAT32,
                                "length", 1, sensor_msgs::PointField::FLOAT32);
  modifier.resize(total);
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z"), index(cloud, "line"),
      length(cloud, "length");
  for (size_t k = 0; k < lines_in_base.size(); ++k) {
    const LineSegment& line = lines_in_base[k];
    const int samples = SamplesAlong(line);
    for (int i = 0; i < samples; ++i) {
      const double t = samples > 1 ? static_cast<double>(i) / (samples - 1) : 0.0;
      const Eigen::Vector2d p = line.start + t * (line.end - line.start);
      double wx, wy;
      base_in_map.transformPoint(p.x(), p.y(), &wx, &wy);
      *x = static_cast<float>(wx);
      *y = static_cast<float>(wy);
      *z = kLandmarkCloudHeight;
      *index = static_cast<float>(k);
      *length = static_cast<float>(line.length());
      ++x, ++y, ++z, ++index, ++length;
    }
  }
  return cloud;
}

sensor_msgs::PointCloud2 PointLandmarkCloud(const std::vector<PointLandmark>& points_in_base,
                                            const Pose2& base_in_map, const std::string& frame_id,
                                            const ros::Time& stamp) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = frame_id;
  cloud.header.stamp = stamp;
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2Fields(4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32,
                                "z", 1, sensor_msgs::PointField::FLOAT32, "sigma", 1,
                                sensor_msgs::PointField::FLOAT32);
  modifier.resize(points_in_base.size());
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z"), sigma(cloud, "sigma");
  for (const PointLandmark& point : points_in_base) {
    double wx, wy;
    base_in_map.transformPoint(point.position.x(), point.position.y(), &wx, &wy);
    // The covariance is symmetric; a rotation does not change its eigenvalues.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(point.covariance, Eigen::EigenvaluesOnly);
    *x = static_cast<float>(wx);
    *y = static_cast<float>(wy);
    *z = kLandmarkCloudHeight;
    *sigma = static_cast<float>(std::sqrt(std::max(0.0, eigen.eigenvalues().maxCoeff())));
    ++x, ++y, ++z, ++sigma;
  }
  return cloud;
}

}  // namespace tag_amcl
