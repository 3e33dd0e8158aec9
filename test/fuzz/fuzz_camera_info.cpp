// camera_info fields as tag_localizer_node takes them: FromCameraInfoMsg,
// ValidateCameraCalibration, the TagFrameLocalizer built (first message) or
// recalibrated (later ones), then, when the message's size is the seed
// frame's (test/fuzz/data/tags_640x360.png, two tags in view), that frame
// processed with the calibration: detection, undistortion, pose solution.
// Input layout: fuzz_support.h ("camera_info").
#include <opencv2/imgcodecs.hpp>
#include <sensor_msgs/CameraInfo.h>

#include "fuzz_support.h"
#include "tag_amcl/ros/tag_msg_conversion.h"

using namespace tag_amcl;

TAG_AMCL_FUZZ_TARGET(fuzz_camera_info) {
  static const cv::Mat frame = cv::imread(fuzz::RepoPath("test/fuzz/data/tags_640x360.png"), cv::IMREAD_GRAYSCALE);
  static std::unique_ptr<TagFrameLocalizer> localizer;
  if (frame.empty()) abort();

  fuzz::InputReader in(data, size);
  sensor_msgs::CameraInfo msg;
  msg.width = in.take<uint32_t>();
  msg.height = in.take<uint32_t>();
  msg.distortion_model = in.string();
  const int count = in.take<uint8_t>();
  for (int k = 0; k < count && in.remaining() > 0; ++k) msg.D.push_back(in.take<double>());
  for (double& v : msg.K) v = in.take<double>();
  for (double& v : msg.R) v = in.take<double>();
  for (double& v : msg.P) v = in.take<double>();
  const bool process = in.take<uint8_t>() != 0;

  const CameraCalibration calibration = FromCameraInfoMsg(msg);
  if (!ValidateCameraCalibration(calibration).empty()) return 0;
  try {
    if (!localizer) {
      localizer = std::make_unique<TagFrameLocalizer>(fuzz::FactoryTagMap(), fuzz::TagNodeParams().localizer,
                                                      calibration);
    } else {
      localizer->setCalibration(calibration);
    }
  } catch (const std::exception&) {
    return 0;  // the node logs "ignoring camera_info" and goes on
  }
  if (process && frame.cols == static_cast<int>(msg.width) && frame.rows == static_cast<int>(msg.height)) {
    const TagFrameResult result = localizer->process(frame, fuzz::CameraOpticalInBase());
    fuzz::Reached(result.solution.ok ? "seed" : "processed");
  }
  return 0;
}
