#include "tag_amcl/ros/scan_queue.h"

#include <algorithm>

namespace tag_amcl {

void ScanQueue::push(const sensor_msgs::LaserScanConstPtr& scan, const ros::Time& received_at) {
  const auto later = std::upper_bound(
      pending_.begin(), pending_.end(), scan->header.stamp,
      [](const ros::Time& stamp, const Pending& p) { return stamp < p.scan->header.stamp; });
  pending_.insert(later, Pending{scan, received_at});
  while (pending_.size() > params_.max_size) pending_.pop_front();
}

void ScanQueue::process(const tf2_ros::Buffer& tf, const ros::Time& now, const Ready& ready,
                        const Dropped& dropped) {
  while (!pending_.empty()) {
    const Pending front = pending_.front();
    const std::string& frame = front.scan->header.frame_id;
    if (frame.empty()) {
      pending_.pop_front();
      dropped(front.scan, "the scan has an empty frame_id");
      continue;
    }
    // Without an error string: tf2 formats one (snprintf of stamps) for
    // every scan that still waits, at every tf message.
    if (tf.canTransform(params_.target_frame, frame, front.scan->header.stamp)) {
      pending_.pop_front();
      ready(front.scan);
      continue;
    }
    // A frame tf has never heard of, while the target frame is known: no
    // point in waiting for it.
    if (!tf._frameExists(frame) && tf._frameExists(params_.target_frame)) {
      pending_.pop_front();
      dropped(front.scan, "frame '" + frame + "' is not in the tf tree");
      continue;
    }
    // (Time running backwards makes the wait negative: the node's time-jump
    // reset clears the queue then, without a misleading warning.)
    if (now - front.received_at > ros::Duration(params_.timeout)) {
      std::string error;
      tf.canTransform(params_.target_frame, frame, front.scan->header.stamp, &error);
      pending_.pop_front();
      dropped(front.scan, error.empty() ? std::string("no transform") : error);
      continue;
    }
    return;  // the oldest scan must wait; later ones wait behind it
  }
}

}  // namespace tag_amcl
