#include "tag_amcl/ros/sim_publisher.h"

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>

#include "tag_amcl/ros/sim_msg_conversion.h"
#include "tag_amcl/ros/sim_topics.h"

namespace tag_amcl {

SimPublisher::SimPublisher(ros::NodeHandle nh, const Simulator& simulator) : nh_(nh) {
  const Scenario& s = simulator.scenario();
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>(kSimOdomTopic, 50);
  truth_pub_ = nh_.advertise<nav_msgs::Odometry>(kSimGroundTruthTopic, 50);
  if (s.laser_enabled) scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>(kSimScanTopic, 10);
  if (s.camera.enabled) {
    image_pub_ = nh_.advertise<sensor_msgs::Image>(kSimCameraImageTopic, 2);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>(kSimCameraInfoTopic, 2);
    camera_calibration_ = simulator.cameraCalibration();
    camera_optical_frame_ = s.camera.optical_frame_id;
  }
  if (s.omnicam.enabled) omni_pub_ = nh_.advertise<sensor_msgs::Image>(kSimOmniImageTopic, 2);
  std::vector<geometry_msgs::TransformStamped> mounts;
  for (const SimStaticTransform& t : simulator.staticTransforms()) {
    mounts.push_back(ToTransformMsg(t.transform, t.parent, t.child, simulator.startTime()));
  }
  static_tf_.sendTransform(mounts);
}

void SimPublisher::onOdometry(const SimOdometry& odometry) {
  tf_.sendTransform(ToOdomTransformMsg(odometry));
  odom_pub_.publish(ToOdometryMsg(odometry));
  published_ += 2;
}

void SimPublisher::onGroundTruth(const SimGroundTruth& truth) {
  truth_pub_.publish(ToGroundTruthMsg(truth));
  ++published_;
}

void SimPublisher::onScan(const SimScan& scan) {
  scan_pub_.publish(ToLaserScanMsg(scan));
  ++published_;
}

void SimPublisher::onCameraImage(const SimImage& image) {
  if (!image.image.empty()) image_pub_.publish(ToImageMsg(image));
  if (camera_calibration_) info_pub_.publish(ToCameraInfoMsg(*camera_calibration_, camera_optical_frame_, image.stamp));
  published_ += 2;
}

void SimPublisher::onOmniImage(const SimImage& image) {
  if (!image.image.empty()) omni_pub_.publish(ToImageMsg(image));
  ++published_;
}

}  // namespace tag_amcl
