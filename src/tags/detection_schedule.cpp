#include "tag_amcl/tags/detection_schedule.h"

namespace tag_amcl {

bool DetectionSchedule::decode(double stamp) {
  // Image time that went back (a bag started again) starts the count afresh.
  const bool due = fullRate() || !decoded_any_ || stamp < last_decoded_ ||
                   stamp - last_decoded_ >= 1.0 / tracking_rate_;
  if (due) {
    decoded_any_ = true;
    last_decoded_ = stamp;
  }
  return due;
}

}  // namespace tag_amcl
