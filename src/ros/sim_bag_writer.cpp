#include "tag_amcl/ros/sim_bag_writer.h"

#include <tf2_msgs/TFMessage.h>

#include <stdexcept>

#include "tag_amcl/ros/sim_msg_conversion.h"

namespace tag_amcl {

SimBagWriter::SimBagWriter(const std::string& path, const Simulator& simulator, const SimBagOptions& options)
    : options_(options) {
  try {
    bag_.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot write bag " + path + ": " + e.what());
  }
  if (options_.compression == "lz4") bag_.setCompression(rosbag::compression::LZ4);
  else if (options_.compression == "bz2") bag_.setCompression(rosbag::compression::BZ2);
  else if (options_.compression != "none") {
    throw std::runtime_error("compression '" + options_.compression + "' must be none, lz4 or bz2");
  }
  camera_calibration_ = simulator.cameraCalibration();
  camera_optical_frame_ = simulator.scenario().camera.optical_frame_id;
  tf2_msgs::TFMessage mounts;
  for (const SimStaticTransform& t : simulator.staticTransforms()) {
    mounts.transforms.push_back(ToTransformMsg(t.transform, t.parent, t.child, simulator.startTime()));
  }
  // Latched, as tf2_ros::StaticTransformBroadcaster publishes it, so
  // `rosbag play` hands it to late subscribers too.
  // A given connection header replaces rosbag's own, so it carries the
  // type, md5sum and definition too.
  auto header = boost::make_shared<ros::M_string>();
  (*header)["type"] = ros::message_traits::datatype<tf2_msgs::TFMessage>();
  (*header)["md5sum"] = ros::message_traits::md5sum<tf2_msgs::TFMessage>();
  (*header)["message_definition"] = ros::message_traits::definition<tf2_msgs::TFMessage>();
  (*header)["latching"] = "1";
  (*header)["callerid"] = "/tag_amcl_sim";
  bag_.write("/tf_static", ToRosTime(simulator.startTime()), mounts, header);
  ++counts_["/tf_static"];
}

SimBagWriter::~SimBagWriter() { close(); }

void SimBagWriter::close() {
  if (bag_.isOpen()) bag_.close();
}

template <typename M>
void SimBagWriter::write(const std::string& topic, SimTime stamp, const M& msg) {
  bag_.write(topic, ToRosTime(stamp), msg);
  ++counts_[topic];
}

void SimBagWriter::onOdometry(const SimOdometry& odometry) {
  write("/odom", odometry.stamp, ToOdometryMsg(odometry));
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(ToOdomTransformMsg(odometry));
  write("/tf", odometry.stamp, tf);
}

void SimBagWriter::onGroundTruth(const SimGroundTruth& truth) {
  if (options_.write_ground_truth) write("/ground_truth", truth.stamp, ToGroundTruthMsg(truth));
}

void SimBagWriter::onScan(const SimScan& scan) { write("/scan", scan.stamp, ToLaserScanMsg(scan)); }

void SimBagWriter::onCameraImage(const SimImage& image) {
  write("/camera/image_raw", image.stamp, ToImageMsg(image));
  if (camera_calibration_) {
    write("/camera/camera_info", image.stamp,
          ToCameraInfoMsg(*camera_calibration_, camera_optical_frame_, image.stamp));
  }
}

void SimBagWriter::onOmniImage(const SimImage& image) {
  write("/omnicam/image_raw", image.stamp, ToImageMsg(image));
}

}  // namespace tag_amcl
