// sensor_msgs/Image (+ the size its camera_info gives) as
// tag_localizer_node's imageReceived takes it: ImageProblem, cv_bridge's
// conversion to mono8, the image-vs-camera_info size check, then
// TagFrameLocalizer::process (libapriltag, corner refinement, pose solution).
// Input layout: fuzz_support.h ("image").
#include <boost/make_shared.hpp>
#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include "fuzz_support.h"
#include "tag_amcl/ros/image_checks.h"
#include "tag_amcl/ros/message_checks.h"

using namespace tag_amcl;

namespace {
// Processes `gray` as processFrame does, recalibrating for a new size.
void Process(const cv::Mat& gray, unsigned info_width, unsigned info_height) {
  static std::unique_ptr<TagFrameLocalizer> localizer;
  if (gray.cols != static_cast<int>(info_width) || gray.rows != static_cast<int>(info_height)) return;
  fuzz::ProcessGrayFrame(gray, &localizer);
}
}  // namespace

TAG_AMCL_FUZZ_TARGET(fuzz_image) {
  fuzz::InputReader in(data, size);
  auto msg = boost::make_shared<sensor_msgs::Image>();
  msg->header.frame_id = "camera_optical_frame";
  msg->width = in.take<uint32_t>();
  msg->height = in.take<uint32_t>();
  msg->step = in.take<uint32_t>();
  msg->is_bigendian = in.take<uint8_t>();
  msg->encoding = in.string();
  unsigned info_width = in.take<uint32_t>();
  unsigned info_height = in.take<uint32_t>();
  msg->data = in.rest();
  if (info_width == 0) info_width = msg->width;
  if (info_height == 0) info_height = msg->height;

  if (!ImageProblem(*msg).empty()) return 0;
  cv_bridge::CvImageConstPtr image;
  try {
    image = cv_bridge::toCvShare(msg, sensor_msgs::image_encodings::MONO8);
  } catch (const cv_bridge::Exception&) {
    return 0;  // logged by the node
  }
  Process(image->image, info_width, info_height);
  return 0;
}
