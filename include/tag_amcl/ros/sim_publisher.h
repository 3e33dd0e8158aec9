#pragma once
// Publishes the simulator's samples as a real Robotino's drivers would: the
// S300's `scan`, the base's `odom` and tf odom -> base_link, the camera
// driver's `camera/image_raw` + `camera/camera_info`, the omnicamera's
// `omnicam/image_raw`, the sensor mounts on /tf_static, and the simulator's
// own `ground_truth`. Never map -> odom: that is the localizer's job.

#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "tag_amcl/sim/simulator.h"
#include "tag_amcl/sim/simulator_sink.h"

namespace tag_amcl {

class SimPublisher : public SimulatorSink {
 public:
  // Advertises every topic of the enabled sensors in `nh`'s namespace and
  // latches the sensor mounts (stamped with the run's start).
  SimPublisher(ros::NodeHandle nh, const Simulator& simulator);

  void onOdometry(const SimOdometry& odometry) override;
  void onGroundTruth(const SimGroundTruth& truth) override;
  void onScan(const SimScan& scan) override;
  void onCameraImage(const SimImage& image) override;
  void onOmniImage(const SimImage& image) override;
  bool wantsCameraPixels() const override { return image_pub_.getNumSubscribers() > 0; }
  bool wantsOmniPixels() const override { return omni_pub_.getNumSubscribers() > 0; }

  // Messages published so far (all topics).
  long published() const { return published_; }

 private:
  ros::NodeHandle nh_;
  ros::Publisher scan_pub_, odom_pub_, truth_pub_, image_pub_, info_pub_, omni_pub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  const CameraCalibration* camera_calibration_ = nullptr;
  std::string camera_optical_frame_;
  long published_ = 0;
};

}  // namespace tag_amcl
