#pragma once
// amcl's save_pose_rate: the estimate stored on the parameter server, so that
// a node restarted under the same master resumes where it was. The writes
// (XML-RPC calls to the master) run on a thread of their own, so a slow or
// vanished master never holds up a scan.
//
// Two places per save: amcl's keys ~initial_pose_x/_y/_a, ~initial_cov_xx/_yy/_aa
// (what any amcl user expects), and ~saved_pose, one struct written in one
// call: the same estimate with its odometry pose and time, so a restarted node
// can carry it forward by the odometry since. The amcl keys are six calls, so
// a node killed while writing them leaves some at the previous save's values:
// ~saved_pose keeps those too (before_*), and a restart recognizes the amcl keys
// as the save's when each is either, and as a pose set by someone else otherwise.

#include <ros/ros.h>

#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include <Eigen/Core>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

constexpr const char* kSavedPoseKey = "saved_pose";

struct SavedPose {
  Pose2 pose;                  // base_link in the map
  Eigen::Matrix3d covariance;  // x, y, yaw
  Pose2 odom;                  // base_link in odom at the same time
  double stamp = 0.0;          // ROS time of the estimate
};

// A save as a restarted node reads it back from ~saved_pose.
struct SavedPoseRecord {
  SavedPose saved;  // covariance: its diagonal
  // The pose in the amcl keys before this save wrote them (none when they held
  // none: the first save of a node started without an initial pose).
  std::optional<Pose2> before;
};

// ~saved_pose as PoseSaver writes it; nothing when it is absent, has a member
// missing or not a finite number.
std::optional<SavedPoseRecord> ReadSavedPose(const XmlRpc::XmlRpcValue& value);
// Whether ~initial_pose_* (`initial_pose`) hold this save's pose: each value
// is the save's or the one before it (a node killed while writing them), not
// a pose a launch file or user set since.
bool InitialPoseIsSaved(const SavedPoseRecord& record, const Pose2& initial_pose);

class PoseSaver {
 public:
  // Writes under `private_nh`. `amcl_pose` is the pose the amcl keys hold
  // now (the node's initial pose), recorded as `before` of the first save.
  PoseSaver(ros::NodeHandle private_nh, std::optional<Pose2> amcl_pose);
  ~PoseSaver();
  PoseSaver(const PoseSaver&) = delete;
  PoseSaver& operator=(const PoseSaver&) = delete;

  // Queue a write; a newer request replaces one not yet written.
  void save(const SavedPose& saved);
  // Queue the removal of every key above (the pose is no longer believed).
  void forget();
  // Blocks until every queued request is written (tests, shutdown).
  void flush();

 private:
  void run();
  void write(const SavedPose& saved);
  void erase();

  ros::NodeHandle private_nh_;
  std::optional<Pose2> amcl_pose_;  // what the amcl keys hold; the writer thread's
  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::optional<SavedPose> pending_save_;
  bool pending_forget_ = false;
  bool busy_ = false;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace tag_amcl
