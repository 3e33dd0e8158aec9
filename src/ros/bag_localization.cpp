#include "tag_amcl/ros/bag_localization.h"

#include <ros/exception.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "tag_amcl/ros/message_checks.h"
#include "tag_amcl/ros/msg_conversion.h"

namespace tag_amcl {

namespace {

BagRunSummary RunOnOpenBag(rosbag::Bag& bag, const BagRunOptions& options, const LocalizerNodeParams& params,
                           Localizer* localizer, const std::function<void(const ScanRecord&)>& on_scan) {
  // All transforms first: a scan's odometry is interpolated between the tf
  // messages around its stamp, as tf2 does for the node. (Seconds as doubles:
  // ros::Duration throws for a span beyond 2^31 s, which a corrupt stamp gives.)
  rosbag::View tf_view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
  const double span = tf_view.size() ? tf_view.getEndTime().toSec() - tf_view.getBeginTime().toSec() : 0.0;
  tf2::BufferCore tf_buffer(ros::Duration(std::min(span + 60.0, 1e9)));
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
  double first_stamp = 0.0, last_stamp = 0.0;
  std::string other_type;
  geometry_msgs::Transform mount;
  for (const rosbag::MessageInstance& m : scan_view) {
    const sensor_msgs::LaserScan::ConstPtr msg = m.instantiate<sensor_msgs::LaserScan>();
    if (!msg) {
      other_type = m.getDataType();
      continue;
    }
    const double stamp = msg->header.stamp.toSec();
    if (!have_first) {
      first_stamp = stamp;
      have_first = true;
    }
    last_stamp = std::max(last_stamp, stamp);
    if (stamp < first_stamp + options.start_offset) continue;
    if (options.duration >= 0.0 && stamp > first_stamp + options.start_offset + options.duration) break;
    ++summary.scans;
    const std::string problem = LaserScanProblem(*msg);
    if (!problem.empty()) {
      if (summary.scans_malformed++ == 0) summary.first_malformed = problem;
      continue;
    }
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
  if (!have_first) {
    throw std::runtime_error("bag " + options.bag_path + ": " + options.scan_topic + " holds " + other_type +
                             ", not sensor_msgs/LaserScan");
  }
  if (summary.scans == 0) {
    throw std::runtime_error("bag " + options.bag_path + ": no scan in the range asked for (--start " +
                             std::to_string(options.start_offset) + " s; the scans span " +
                             std::to_string(last_stamp - first_stamp) + " s)");
  }
  if (summary.scans_malformed == summary.scans) {
    throw std::runtime_error("bag " + options.bag_path + ": every scan on " + options.scan_topic +
                             " is malformed: " + summary.first_malformed);
  }
  if (summary.scans_processed == 0) {
    throw std::runtime_error("no scan of " + options.bag_path + " has odometry (tf " +
                             params.odom_frame_id + " -> " + params.base_frame_id + ")");
  }
  return summary;
}

}  // namespace

BagRunSummary RunLocalizerOnBag(const BagRunOptions& options, const LocalizerNodeParams& params,
                                Localizer* localizer,
                                const std::function<void(const ScanRecord&)>& on_scan) {
  rosbag::Bag bag;
  try {
    bag.open(options.bag_path, rosbag::bagmode::Read);
    return RunOnOpenBag(bag, options, params, localizer, on_scan);
  } catch (const rosbag::BagException& e) {
    // A truncated or corrupted bag fails while it is read, not only when opened.
    throw std::runtime_error("bag " + options.bag_path + " cannot be read: " + e.what());
  } catch (const ros::Exception& e) {
    throw std::runtime_error("bag " + options.bag_path + ": " + e.what());
  }
}

}  // namespace tag_amcl
