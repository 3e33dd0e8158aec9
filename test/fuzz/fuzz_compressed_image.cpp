// sensor_msgs/CompressedImage as tag_localizer_node's compressedImageReceived
// takes it: CompressedImageProblem, the header's size against camera_info
// (CompressedImageSizeProblem, before decoding), cv::imdecode to gray, the
// decoded size against camera_info, then TagFrameLocalizer::process.
// The camera_info size comes with the input, limited to the C920's largest
// mode (1920x1080; larger or 0: 640x360): a camera of gigapixels would be
// slow by its nature, not by a fault.
// Input layout: fuzz_support.h ("compressed").
#include <opencv2/imgcodecs.hpp>
#include <sensor_msgs/CompressedImage.h>

#include "fuzz_support.h"
#include "tag_amcl/ros/image_checks.h"
#include "tag_amcl/ros/message_checks.h"

using namespace tag_amcl;

TAG_AMCL_FUZZ_TARGET(fuzz_compressed_image) {
  static std::unique_ptr<TagFrameLocalizer> localizer;
  fuzz::InputReader in(data, size);
  sensor_msgs::CompressedImage msg;
  msg.format = in.string();
  unsigned info_width = in.take<uint32_t>();
  unsigned info_height = in.take<uint32_t>();
  msg.data = in.rest();

  if (info_width == 0 || info_height == 0 || info_width > 1920 || info_height > 1080) {
    info_width = 640;
    info_height = 360;
  }
  if (!CompressedImageProblem(msg).empty()) return 0;
  if (!CompressedImageSizeProblem(msg, info_width, info_height).empty()) return 0;
  fuzz::Reached("header_checked");
  cv::Mat gray;
  try {
    gray = cv::imdecode(msg.data, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
    gray.release();
  }
  if (gray.empty()) return 0;
  if (gray.cols != static_cast<int>(info_width) || gray.rows != static_cast<int>(info_height)) return 0;
  fuzz::ProcessGrayFrame(gray, &localizer);
  return 0;
}
