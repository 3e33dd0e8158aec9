#pragma once
// Conversions between the tag localizer's core results and ROS messages:
// camera_info -> CameraCalibration, a frame's TagFrameResult -> the
// ~detections, ~stations and ~markers messages. Free functions, no state.

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <sensor_msgs/CameraInfo.h>
#include <std_msgs/Header.h>
#include <tag_amcl/StationPoseArray.h>
#include <tag_amcl/TagDetectionArray.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <string>

#include "tag_amcl/camera/camera_calibration.h"
#include "tag_amcl/tags/tag_frame_localizer.h"

namespace tag_amcl {

CameraCalibration FromCameraInfoMsg(const sensor_msgs::CameraInfo& msg);

geometry_msgs::Pose ToPoseMsg(const Eigen::Isometry3d& pose);
Eigen::Isometry3d ToIsometry(const geometry_msgs::Transform& transform);

// header: the image's stamp and camera frame.
tag_amcl::TagDetectionArray ToTagDetectionArray(const TagFrameResult& result,
                                                const std_msgs::Header& header);

// header: the image's stamp, frame = the base frame.
tag_amcl::StationPoseArray ToStationPoseArray(const TagFrameResult& result,
                                              const std_msgs::Header& header);

// Markers in the base frame: each tag seen as a thin box at its measured pose
// (green: used in the seed, orange: known but not used, red: not in the tag
// map) with its id; `seed` (map frame) as an arrow when the frame gave one.
visualization_msgs::MarkerArray ToTagMarkers(const TagFrameResult& result,
                                             const std_msgs::Header& base_header,
                                             const std::string& global_frame,
                                             const TagMap& tag_map);

}  // namespace tag_amcl
