#pragma once
// amcl's save_pose_rate: the estimate stored on the parameter server, so that
// a node restarted under the same master resumes where it was. The writes
// (a dozen XML-RPC calls to the master) run on a thread of their own, so a
// slow or vanished master never holds up a scan.

#include <ros/ros.h>

#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include <Eigen/Core>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

struct SavedPose {
  Pose2 pose;                  // base_link in the map
  Eigen::Matrix3d covariance;  // x, y, yaw
  Pose2 odom;                  // base_link in odom at the same time
  double stamp = 0.0;          // ROS time of the estimate
};

class PoseSaver {
 public:
  // Writes under `private_nh`: initial_pose_x/_y/_a and initial_cov_xx/_yy/_aa
  // (amcl's keys), saved_pose_x/_y/_a, saved_odom_x/_y/_a and saved_pose_stamp.
  explicit PoseSaver(ros::NodeHandle private_nh);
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
  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::optional<SavedPose> pending_save_;
  bool pending_forget_ = false;
  bool busy_ = false;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace tag_amcl
