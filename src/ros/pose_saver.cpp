#include "tag_amcl/ros/pose_saver.h"

namespace tag_amcl {
namespace {

const char* const kSavedKeys[] = {"initial_pose_x", "initial_pose_y", "initial_pose_a", "initial_cov_xx",
                                  "initial_cov_yy", "initial_cov_aa", "saved_pose_x",   "saved_pose_y",
                                  "saved_pose_a",   "saved_odom_x",   "saved_odom_y",   "saved_odom_a",
                                  "saved_pose_stamp"};

}  // namespace

PoseSaver::PoseSaver(ros::NodeHandle private_nh) : private_nh_(private_nh), thread_([this] { run(); }) {}

PoseSaver::~PoseSaver() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void PoseSaver::save(const SavedPose& saved) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_save_ = saved;
    pending_forget_ = false;
  }
  wake_.notify_all();
}

void PoseSaver::forget() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_save_.reset();
    pending_forget_ = true;
  }
  wake_.notify_all();
}

void PoseSaver::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return !busy_ && !pending_save_ && !pending_forget_; });
}

void PoseSaver::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_save_ || pending_forget_; });
    // Whatever is queued at shutdown is still written: the last pose is the one a restart wants.
    if (!pending_save_ && !pending_forget_) return;
    const std::optional<SavedPose> saved = pending_save_;
    const bool forget = pending_forget_;
    pending_save_.reset();
    pending_forget_ = false;
    busy_ = true;
    lock.unlock();
    if (saved) write(*saved);
    if (forget) erase();
    lock.lock();
    busy_ = false;
    idle_.notify_all();
    if (stop_ && !pending_save_ && !pending_forget_) return;
  }
}

void PoseSaver::write(const SavedPose& saved) {
  // The amcl keys last: a restart that reads them finds the saved_* beside them.
  private_nh_.setParam("saved_pose_x", saved.pose.x);
  private_nh_.setParam("saved_pose_y", saved.pose.y);
  private_nh_.setParam("saved_pose_a", saved.pose.yaw);
  private_nh_.setParam("saved_odom_x", saved.odom.x);
  private_nh_.setParam("saved_odom_y", saved.odom.y);
  private_nh_.setParam("saved_odom_a", saved.odom.yaw);
  private_nh_.setParam("saved_pose_stamp", saved.stamp);
  private_nh_.setParam("initial_pose_x", saved.pose.x);
  private_nh_.setParam("initial_pose_y", saved.pose.y);
  private_nh_.setParam("initial_pose_a", saved.pose.yaw);
  private_nh_.setParam("initial_cov_xx", saved.covariance(0, 0));
  private_nh_.setParam("initial_cov_yy", saved.covariance(1, 1));
  private_nh_.setParam("initial_cov_aa", saved.covariance(2, 2));
}

void PoseSaver::erase() {
  for (const char* key : kSavedKeys) private_nh_.deleteParam(key);
}

}  // namespace tag_amcl
