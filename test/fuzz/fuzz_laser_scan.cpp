// sensor_msgs/LaserScan as tag_amcl_node takes it: LaserScanProblem,
// IntensitiesProblem and HasUsableRange; an accepted scan then goes through
// ToCoreScan with the laser's mount (level, upside down, turned, tilted) and a
// forced Localizer update (motion, likelihood field, resampling, the kidnap
// monitor) on a small map.
// Input layout: fuzz_support.h ("scan").
#include <sensor_msgs/LaserScan.h>

#include <cmath>

#include "fuzz_support.h"
#include "tag_amcl/ros/message_checks.h"
#include "tag_amcl/ros/msg_conversion.h"

using namespace tag_amcl;

TAG_AMCL_FUZZ_TARGET(fuzz_laser_scan) {
  fuzz::InputReader in(data, size);
  sensor_msgs::LaserScan msg;
  msg.header.frame_id = "laser";
  msg.angle_min = in.take<float>();
  msg.angle_max = in.take<float>();
  msg.angle_increment = in.take<float>();
  msg.time_increment = in.take<float>();
  msg.scan_time = in.take<float>();
  msg.range_min = in.take<float>();
  msg.range_max = in.take<float>();
  const int mount = in.take<uint8_t>() % 4;
  const uint32_t count = in.take<uint32_t>();
  for (uint32_t k = 0; k < count && in.remaining() >= sizeof(float); ++k) msg.ranges.push_back(in.take<float>());
  while (in.remaining() >= sizeof(float)) msg.intensities.push_back(in.take<float>());

  if (!LaserScanProblem(msg).empty()) return 0;
  (void)IntensitiesProblem(msg);
  (void)HasUsableRange(msg);

  geometry_msgs::Transform t;
  t.translation.x = 0.1;
  t.translation.z = 0.2;
  t.rotation.w = 1.0;
  if (mount == 1) {  // upside down: 180 deg about x
    t.rotation.w = 0.0;
    t.rotation.x = 1.0;
  } else if (mount == 2) {  // turned 90 deg about z
    t.rotation.w = t.rotation.z = std::sqrt(0.5);
  } else if (mount == 3) {  // pitched 60 deg: not planar, refused
    t.rotation.w = std::cos(M_PI / 6);
    t.rotation.y = std::sin(M_PI / 6);
  }
  LaserScan scan;
  if (!ToCoreScan(msg, t, fuzz::NodeParams().laser_angle_increment_override, &scan)) return 0;
  scan.stamp = 100.0;

  Localizer localizer(fuzz::NodeParams().localizer, fuzz::SmallMap());
  localizer.setPose(Pose2(0.5, 0.5, 0.0), Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal().toDenseMatrix());
  localizer.requestNoMotionUpdate();
  (void)localizer.processScan(Pose2(0.0, 0.0, 0.0), scan);
  scan.stamp = 100.1;
  if (localizer.processScan(Pose2(0.3, 0.0, 0.2), scan).used_beams > 0) fuzz::Reached("scored");
  return 0;
}
