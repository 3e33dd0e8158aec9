#include "tag_amcl/ros/pose_saver.h"

#include <cmath>

namespace tag_amcl {
namespace {

const char* const kAmclKeys[] = {"initial_pose_x", "initial_pose_y", "initial_pose_a",
                                 "initial_cov_xx", "initial_cov_yy", "initial_cov_aa"};

// A number of ~saved_pose (the master may hand back a whole number as int).
bool Member(const XmlRpc::XmlRpcValue& value, const char* name, double* out) {
  if (!value.hasMember(name)) return false;
  XmlRpc::XmlRpcValue member = value[name];  // operator[] of a const value is not const-safe
  if (member.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    *out = static_cast<double>(member);
  } else if (member.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *out = static_cast<int>(member);
  } else {
    return false;
  }
  return std::isfinite(*out);
}

}  // namespace

std::optional<SavedPoseRecord> ReadSavedPose(const XmlRpc::XmlRpcValue& value) {
  if (value.getType() != XmlRpc::XmlRpcValue::TypeStruct) return std::nullopt;
  SavedPoseRecord r;
  double cov_xx, cov_yy, cov_aa;
  const bool whole = Member(value, "x", &r.saved.pose.x) && Member(value, "y", &r.saved.pose.y) &&
                     Member(value, "a", &r.saved.pose.yaw) && Member(value, "cov_xx", &cov_xx) &&
                     Member(value, "cov_yy", &cov_yy) && Member(value, "cov_aa", &cov_aa) &&
                     Member(value, "odom_x", &r.saved.odom.x) && Member(value, "odom_y", &r.saved.odom.y) &&
                     Member(value, "odom_a", &r.saved.odom.yaw) && Member(value, "stamp", &r.saved.stamp);
  if (!whole || !(cov_xx >= 0.0 && cov_yy >= 0.0 && cov_aa >= 0.0)) return std::nullopt;
  r.saved.covariance = Eigen::Vector3d(cov_xx, cov_yy, cov_aa).asDiagonal();
  Pose2 before;
  if (Member(value, "before_x", &before.x) && Member(value, "before_y", &before.y) &&
      Member(value, "before_a", &before.yaw)) {
    r.before = before;
  }
  return r;
}

bool InitialPoseIsSaved(const SavedPoseRecord& record, const Pose2& initial_pose) {
  const Pose2& now = record.saved.pose;
  const Pose2 before = record.before.value_or(now);
  const auto either = [](double value, double a, double b) { return value == a || value == b; };
  return either(initial_pose.x, now.x, before.x) && either(initial_pose.y, now.y, before.y) &&
         either(initial_pose.yaw, now.yaw, before.yaw);
}

PoseSaver::PoseSaver(ros::NodeHandle private_nh, std::optional<Pose2> amcl_pose)
    : private_nh_(private_nh), amcl_pose_(amcl_pose), thread_([this] { run(); }) {}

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
  // ~saved_pose first, in one call; then the amcl keys (see the header).
  XmlRpc::XmlRpcValue record;
  record["x"] = saved.pose.x;
  record["y"] = saved.pose.y;
  record["a"] = saved.pose.yaw;
  record["cov_xx"] = saved.covariance(0, 0);
  record["cov_yy"] = saved.covariance(1, 1);
  record["cov_aa"] = saved.covariance(2, 2);
  record["odom_x"] = saved.odom.x;
  record["odom_y"] = saved.odom.y;
  record["odom_a"] = saved.odom.yaw;
  record["stamp"] = saved.stamp;
  if (amcl_pose_) {
    record["before_x"] = amcl_pose_->x;
    record["before_y"] = amcl_pose_->y;
    record["before_a"] = amcl_pose_->yaw;
  }
  private_nh_.setParam(kSavedPoseKey, record);
  private_nh_.setParam("initial_pose_x", saved.pose.x);
  private_nh_.setParam("initial_pose_y", saved.pose.y);
  private_nh_.setParam("initial_pose_a", saved.pose.yaw);
  private_nh_.setParam("initial_cov_xx", saved.covariance(0, 0));
  private_nh_.setParam("initial_cov_yy", saved.covariance(1, 1));
  private_nh_.setParam("initial_cov_aa", saved.covariance(2, 2));
  amcl_pose_ = saved.pose;
}

void PoseSaver::erase() {
  // The amcl keys first: a node killed in between leaves no pose to resume from.
  for (const char* key : kAmclKeys) private_nh_.deleteParam(key);
  private_nh_.deleteParam(kSavedPoseKey);
  amcl_pose_.reset();
}

}  // namespace tag_amcl
