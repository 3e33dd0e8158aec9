// tag_amcl_sensor_mounts: the robot's sensor mounts as static tf, from a
// parameter list (config/robotino_mounts.yaml), so a Robotino launch needs no
// URDF. Debian's ROS packages have no tf2_ros static_transform_publisher
// executable; this is that, for a list:
//   mounts:
//     - {parent: base_link, child: laser, xyz: [0.12, 0, 0.2], rpy: [0, 0, 0]}
//     - {parent: camera_link, child: camera_optical_frame, xyz: [0, 0, 0], rpy: ["-90deg", 0, "-90deg"]}
// rpy in rad, or strings "..deg". Refuses to start, with one line, on a bad entry.
#include <ros/ros.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "tag_amcl/common/angles.h"

namespace {

double Number(XmlRpc::XmlRpcValue& v, const std::string& where) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeDouble: return static_cast<double>(v);
    case XmlRpc::XmlRpcValue::TypeInt: return static_cast<int>(v);
    case XmlRpc::XmlRpcValue::TypeString: {
      const std::string s = static_cast<std::string>(v);
      double value = 0.0;
      if (tag_amcl::ParseAngle(s, &value)) return value;
      throw std::runtime_error(where + ": '" + s + "' is not a number (rad) or '..deg'");
    }
    default: throw std::runtime_error(where + ": not a number");
  }
}

std::vector<double> Triple(XmlRpc::XmlRpcValue& entry, const char* key, const std::string& where) {
  if (!entry.hasMember(key)) return {0.0, 0.0, 0.0};
  XmlRpc::XmlRpcValue& list = entry[key];
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray || list.size() != 3) {
    throw std::runtime_error(where + "." + key + ": must be a list of 3 numbers");
  }
  std::vector<double> out;
  for (int i = 0; i < 3; ++i) {
    out.push_back(Number(list[i], where + "." + key + "[" + std::to_string(i) + "]"));
    if (!std::isfinite(out.back())) throw std::runtime_error(where + "." + key + ": not finite");
  }
  return out;
}

std::string Frame(XmlRpc::XmlRpcValue& entry, const char* key, const std::string& where) {
  if (!entry.hasMember(key) || entry[key].getType() != XmlRpc::XmlRpcValue::TypeString ||
      static_cast<std::string>(entry[key]).empty()) {
    throw std::runtime_error(where + "." + key + ": a frame id is required");
  }
  return static_cast<std::string>(entry[key]);
}

std::vector<geometry_msgs::TransformStamped> LoadMounts(const ros::NodeHandle& private_nh) {
  XmlRpc::XmlRpcValue list;
  if (!private_nh.getParam("mounts", list) || list.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      list.size() == 0) {
    throw std::runtime_error("~mounts must be a non-empty list of {parent, child, xyz, rpy} "
                             "(e.g. rosparam load config/robotino_mounts.yaml)");
  }
  std::vector<geometry_msgs::TransformStamped> out;
  const ros::Time now = ros::Time::now();
  for (int i = 0; i < list.size(); ++i) {
    const std::string where = "~mounts[" + std::to_string(i) + "]";
    if (list[i].getType() != XmlRpc::XmlRpcValue::TypeStruct) throw std::runtime_error(where + ": not a mapping");
    geometry_msgs::TransformStamped t;
    t.header.stamp = now;
    t.header.frame_id = Frame(list[i], "parent", where);
    t.child_frame_id = Frame(list[i], "child", where);
    const std::vector<double> xyz = Triple(list[i], "xyz", where), rpy = Triple(list[i], "rpy", where);
    t.transform.translation.x = xyz[0];
    t.transform.translation.y = xyz[1];
    t.transform.translation.z = xyz[2];
    tf2::Quaternion q;
    q.setRPY(rpy[0], rpy[1], rpy[2]);
    t.transform.rotation.x = q.x();
    t.transform.rotation.y = q.y();
    t.transform.rotation.z = q.z();
    t.transform.rotation.w = q.w();
    out.push_back(t);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sensor_mounts");
  ros::NodeHandle nh, private_nh("~");
  try {
    const std::vector<geometry_msgs::TransformStamped> mounts = LoadMounts(private_nh);
    tf2_ros::StaticTransformBroadcaster broadcaster;
    broadcaster.sendTransform(mounts);
    for (const auto& t : mounts) {
      ROS_INFO("sensor_mounts: %s -> %s at (%.3f, %.3f, %.3f)", t.header.frame_id.c_str(),
               t.child_frame_id.c_str(), t.transform.translation.x, t.transform.translation.y,
               t.transform.translation.z);
    }
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("sensor_mounts: %s", e.what());
    return 1;
  }
  return 0;
}
