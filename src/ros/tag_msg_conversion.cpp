#include "tag_amcl/ros/tag_msg_conversion.h"

#include <cmath>

#include "tag_amcl/ros/msg_conversion.h"

namespace tag_amcl {

CameraCalibration FromCameraInfoMsg(const sensor_msgs::CameraInfo& msg) {
  CameraCalibration c;
  c.width = static_cast<int>(msg.width);
  c.height = static_cast<int>(msg.height);
  c.camera_name = msg.header.frame_id;
  c.distortion_model = msg.distortion_model.empty() ? "none" : msg.distortion_model;
  c.D.assign(msg.D.begin(), msg.D.end());
  for (int r = 0; r < 3; ++r) {
    for (int q = 0; q < 3; ++q) {
      c.K(r, q) = msg.K[r * 3 + q];
      c.R(r, q) = msg.R[r * 3 + q];
    }
    for (int q = 0; q < 4; ++q) c.P(r, q) = msg.P[r * 4 + q];
  }
  return c;
}

geometry_msgs::Pose ToPoseMsg(const Eigen::Isometry3d& pose) {
  geometry_msgs::Pose msg;
  msg.position.x = pose.translation().x();
  msg.position.y = pose.translation().y();
  msg.position.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.rotation());
  msg.orientation.x = q.x();
  msg.orientation.y = q.y();
  msg.orientation.z = q.z();
  msg.orientation.w = q.w();
  return msg;
}

Eigen::Isometry3d ToIsometry(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  pose.linear() =
      Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return pose;
}

tag_amcl::TagDetectionArray ToTagDetectionArray(const TagFrameResult& result,
                                                const std_msgs::Header& header) {
  tag_amcl::TagDetectionArray msg;
  msg.header = header;
  msg.solver = result.solver;
  msg.seed_published = result.solution.ok;
  msg.why_not = result.solution.ok ? "" : result.solution.why_not;
  for (const TagRecord& r : result.tags) {
    tag_amcl::DetectedTag d;
    d.id = r.detection.id;
    d.family = r.detection.family;
    d.station = r.station;
    d.hamming = r.detection.hamming;
    d.decision_margin = static_cast<float>(r.detection.decision_margin);
    for (int k = 0; k < 4; ++k) {
      d.corners[2 * k] = r.detection.corners[k].x();
      d.corners[2 * k + 1] = r.detection.corners[k].y();
    }
    d.corners_refined = r.detection.corners_refined;
    if (r.measured) {
      d.pose_in_camera = ToPoseMsg(r.tag_in_camera);
      d.pose_in_base = ToPoseMsg(r.tag_in_base);
      d.range = r.observation.range();
      d.incidence = r.observation.incidence;
      d.position_sigma = r.position_sigma;
    } else {
      d.pose_in_camera.orientation.w = d.pose_in_base.orientation.w = 1.0;
    }
    d.known = r.known;
    d.used = r.used;
    d.reason = r.reason;
    msg.detections.push_back(d);
  }
  return msg;
}

tag_amcl::StationPoseArray ToStationPoseArray(const TagFrameResult& result,
                                              const std_msgs::Header& header) {
  tag_amcl::StationPoseArray msg;
  msg.header = header;
  for (const StationSighting& s : result.stations) {
    tag_amcl::StationPose p;
    p.station = s.station;
    p.tag_ids = s.tag_ids;
    p.pose_in_base.x = s.station_in_base.x;
    p.pose_in_base.y = s.station_in_base.y;
    p.pose_in_base.theta = s.station_in_base.yaw;
    for (int r = 0; r < 3; ++r) {
      for (int q = 0; q < 3; ++q) p.covariance[r * 3 + q] = s.covariance(r, q);
    }
    msg.stations.push_back(p);
  }
  return msg;
}

namespace {

std_msgs::ColorRGBA Color(float r, float g, float b) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = 0.9f;
  return c;
}

}  // namespace

visualization_msgs::MarkerArray ToTagMarkers(const TagFrameResult& result,
                                             const std_msgs::Header& base_header,
                                             const std::string& global_frame,
                                             const TagMap& tag_map) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header = base_header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);
  int id = 0;
  for (const TagRecord& r : result.tags) {
    if (!r.measured) continue;
    const TagMapEntry* entry = tag_map.find(r.detection.id, r.detection.family);
    const double size = entry ? entry->size : 0.1;
    visualization_msgs::Marker box;
    box.header = base_header;
    box.ns = "tags";
    box.id = id++;
    box.type = visualization_msgs::Marker::CUBE;
    box.pose = ToPoseMsg(r.tag_in_base);
    box.scale.x = size;
    box.scale.y = size;
    box.scale.z = 0.01;
    box.color = r.used ? Color(0.1f, 0.8f, 0.2f) : r.known ? Color(1.0f, 0.6f, 0.0f) : Color(0.9f, 0.1f, 0.1f);
    box.lifetime = ros::Duration(1.0);
    array.markers.push_back(box);

    visualization_msgs::Marker text = box;
    text.ns = "tag_ids";
    text.id = id++;
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.pose.position.z += 0.6 * size + 0.05;
    text.scale.x = text.scale.y = 0.0;
    text.scale.z = 0.12;
    text.text = std::to_string(r.detection.id) + (r.used ? "" : r.known ? " (not used)" : " (unknown)");
    array.markers.push_back(text);
  }
  if (result.solution.ok) {
    visualization_msgs::Marker arrow;
    arrow.header.stamp = base_header.stamp;
    arrow.header.frame_id = global_frame;
    arrow.ns = "tag_seed";
    arrow.id = id++;
    arrow.type = visualization_msgs::Marker::ARROW;
    arrow.pose = ToPoseMsg(result.solution.base_in_map);
    arrow.scale.x = 0.5;
    arrow.scale.y = 0.06;
    arrow.scale.z = 0.06;
    arrow.color = Color(0.2f, 0.4f, 1.0f);
    arrow.lifetime = ros::Duration(2.0);
    array.markers.push_back(arrow);
  }
  return array;
}

}  // namespace tag_amcl
