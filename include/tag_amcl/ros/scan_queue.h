#pragma once
// Scans waiting for their odometry: tf odom -> laser frame at the scan's
// stamp usually arrives just after the scan. Replaces tf2_ros::MessageFilter,
// whose Debian (0.7.6) version loses scans: it releases them out of order
// and leaves some stuck in its queue (races fixed upstream later). Here scans
// are kept in stamp order and handed over in that order once tf can
// transform them, or dropped with the reason after a timeout.

#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>

#include <deque>
#include <functional>
#include <string>

namespace tag_amcl {

class ScanQueue {
 public:
  struct Params {
    std::string target_frame = "odom";  // tf must reach it at the scan's stamp
    size_t max_size = 100;              // oldest scans dropped beyond this
    double timeout = 1.0;               // s (ROS time) a scan may wait for tf
  };
  using Ready = std::function<void(const sensor_msgs::LaserScanConstPtr&)>;
  using Dropped = std::function<void(const sensor_msgs::LaserScanConstPtr&, const std::string& why)>;

  explicit ScanQueue(const Params& params) : params_(params) {}

  // Inserts in stamp order (stable for equal stamps).
  void push(const sensor_msgs::LaserScanConstPtr& scan, const ros::Time& received_at);
  // Hands over, oldest first, every scan tf can transform now; drops scans
  // that waited longer than the timeout, or name a frame tf does not know
  // while tf is otherwise alive. Stops at the first scan that must wait.
  void process(const tf2_ros::Buffer& tf, const ros::Time& now, const Ready& ready,
               const Dropped& dropped);
  void clear() { pending_.clear(); }
  size_t size() const { return pending_.size(); }
  bool empty() const { return pending_.empty(); }

 private:
  struct Pending {
    sensor_msgs::LaserScanConstPtr scan;
    ros::Time received_at;
  };
  const Params params_;
  std::deque<Pending> pending_;
};

}  // namespace tag_amcl
