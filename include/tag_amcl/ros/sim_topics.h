#pragma once
// Topic names of tag_amcl_sim_node and tag_amcl_sim_bag: what a real Robotino
// with an S300, a C920 (usb_cam / any camera driver) and an omnicamera gives.
// Relative names, so the node can be pushed into a namespace.

namespace tag_amcl {

constexpr char kSimScanTopic[] = "scan";
constexpr char kSimOdomTopic[] = "odom";
constexpr char kSimGroundTruthTopic[] = "ground_truth";
constexpr char kSimCameraImageTopic[] = "camera/image_raw";
constexpr char kSimCameraInfoTopic[] = "camera/camera_info";
constexpr char kSimOmniImageTopic[] = "omnicam/image_raw";

}  // namespace tag_amcl
