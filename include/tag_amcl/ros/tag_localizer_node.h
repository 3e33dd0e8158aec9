#pragma once
// tag_localizer_node's ROS wiring: camera images (raw through
// image_transport, or sensor_msgs/CompressedImage) and camera_info in, the
// camera mount from tf; tag_seed, ~detections, ~stations, ~markers and
// ~image_detections out. All the work happens in tag_amcl::TagFrameLocalizer.

#include <image_transport/camera_common.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <tag_amcl/LocalizationStatus.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>

#include "tag_amcl/ros/reason_throttle.h"
#include "tag_amcl/ros/tag_localizer_node_params.h"
#include "tag_amcl/tags/detection_schedule.h"
#include "tag_amcl/tags/tag_frame_localizer.h"

namespace tag_amcl {

class TagLocalizerNode {
 public:
  // Throws std::runtime_error with one line on a bad configuration (bad
  // parameter, unreadable or invalid tag map).
  TagLocalizerNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  void cameraInfoReceived(const sensor_msgs::CameraInfoConstPtr& msg);
  void imageReceived(const sensor_msgs::ImageConstPtr& msg);
  void compressedImageReceived(const sensor_msgs::CompressedImageConstPtr& msg);
  void processFrame(const cv::Mat& gray, const std_msgs::Header& header, const ros::WallTime& started);
  bool cameraMount(const std_msgs::Header& header, Eigen::Isometry3d* camera_in_base);
  void imageWithoutCameraInfo();
  // Whether a frame stamped `stamp` is decoded (detection_schedule.h); false
  // also while nobody subscribes to anything this node publishes.
  bool frameWanted(const ros::Time& stamp);
  void statusReceived(const tag_amcl::LocalizationStatusConstPtr& msg);
  void publishDetectionImage(const cv::Mat& gray, const std_msgs::Header& header,
                             const TagFrameResult& result);

  ros::NodeHandle nh_, private_nh_;
  TagLocalizerNodeParams params_;
  TagMap tag_map_;
  std::unique_ptr<TagFrameLocalizer> localizer_;  // created with the first camera_info
  sensor_msgs::CameraInfoConstPtr camera_info_;
  ros::WallTime images_without_info_since_;  // zero once camera_info arrived

  std::shared_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  image_transport::ImageTransport image_transport_;
  image_transport::Subscriber image_subscriber_;
  image_transport::Publisher detection_image_publisher_;
  ros::Subscriber compressed_subscriber_, camera_info_subscriber_;
  ros::Publisher seed_publisher_, detections_publisher_, stations_publisher_, marker_publisher_;

  uint64_t frames_ = 0, seeds_ = 0;
  DetectionSchedule schedule_{0.0};  // tracking_detection_rate set once loaded
  ros::Subscriber status_subscriber_;  // tag_amcl_node's ~status
  bool status_seen_ = false, seed_wanted_ = true;
  const char* mode_ = nullptr;  // what frameWanted last logged
  ReasonThrottle input_problems_{5.0};  // malformed frames: one line per fault per 5 s
};

}  // namespace tag_amcl
