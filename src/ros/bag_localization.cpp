#include "tag_amcl/ros/bag_localization.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <stdexcept>
#include <vector>

#include "tag_amcl/ros/msg_conversion.h"

namespace tag_amcl {

BagRunSummary RunLocalizerOnBag(const BagRunOptions& options, const LocalizerNodeParams& params,
                                Localizer* localizer,
                                const std::function<void(const ScanRecord&)>& on_scan) {
  rosbag::Bag bag;
  try {
    bag.open(options.bag_path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot open bag " + options.bag_path + ": " + e.what());
  }

  // All transforms first: a scan's odometry is interpolated between the tf
  // messages around its stamp, as tf2 does for the node.
  rosbag::View tf_view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
  const ros::Duration span = tf_view.getEndTime() - tf_view.getBeginTime();
  tf2::BufferCore tf_buffer(span + ros::Duration(60.0));
  for (const rosbag::MessageInstance& m : tf_view) {
    const tf2_msgs::TFMessage::ConstPtr tf = m.instantiate<tf2_msgs::TFMessage>();
    if (!tf) continue;
    const bool is_static = m.getTopic() == "/tf_static";
    for (const auto& t : tf->transforms) tf_buffer.setTransform(t, "bag", is_static);
  }

  rosbag::View scan_view(bag, rosbag::TopicQuery(options.scan_topic));
  if (scan_view.size() == 0) {
    throw std::runtime_error("bag " + options.bag_path + " has no messages on " + options.scan_topic);
  }
  BagRunSummary summary;
  bool have_first = false, have_mount = false;
  double first_stamp = 0.0;
  geometry_msgs::Transform mount;
  for (const rosbag::MessageInstance& m : scan_view) {
    const sensor_msgs::LaserScan::ConstPtr msg = m.instantiate<sensor_msgs::LaserScan>();
    if (!msg) continue;
    const double stamp = msg->header.stamp.toSec();
    if (!have_first) {
      first_stamp = stamp;
      have_first = true;
    }
    if (stamp < first_stamp + options.start_offset) continue;
    if (options.duration >= 0.0 && stamp > first_stamp + options.start_offset + options.duration) break;
    ++summary.scans;
    try {
      if (!have_mount) {
        mount = tf_buffer.lookupTransform(params.base_frame_id, msg->header.frame_id, msg->header.stamp)
                    .transform;
        have_mount = true;
      }
    } catch (const tf2::TransformException&) {
      ++summary.scans_without_odometry;
      continue;
    }
    Pose2 odom_pose;
    try {
      odom_pose = ToPose2(
          tf_buffer.lookupTransform(params.odom_frame_id, params.base_frame_id,
                                    msg->header.stamp + ros::Duration(params.odom_time_offset))
              .transform);
    } catch (const tf2::TransformException&) {
      ++summary.scans_without_odometry;
      continue;
    }
    LaserScan scan;
    if (!ToCoreScan(*msg, mount, params.laser_angle_increment_override, &scan)) {
      throw std::runtime_error("laser frame '" + msg->header.frame_id + "' is tilted out of the plane");
    }
    const auto t0 = std::chrono::steady_clock::now();
    ScanRecord record;
    record.update = localizer->processScan(odom_pose, scan);
    record.update_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    record.stamp = stamp;
    record.pose_in_map = localizer->poseAt(odom_pose);
    record.scan = &scan;
    ++summary.scans_processed;
    if (record.update.filter_updated) ++summary.filter_updates;
    summary.cpu_seconds_in_filter += record.update_ms / 1000.0;
    on_scan(record);
  }
  if (summary.scans > 0 && summary.scans_processed == 0) {
    throw std::runtime_error("no scan of " + options.bag_path + " has odometry (tf " +
                             params.odom_frame_id + " -> " + params.base_frame_id + ")");
  }
  return summary;
}

}  // namespace tag_amcl
