// Camera calibration YAML (ROS camera_info format; the simulator's and the
// tools' --calibration): LoadCameraCalibration, ValidateCameraCalibration,
// then a TagFrameLocalizer with it, as a node builds one.
#include "fuzz_support.h"

using namespace tag_amcl;

TAG_AMCL_FUZZ_TARGET(fuzz_camera_calibration) {
  const std::string path = fuzz::WriteScratchFile("camera.yaml", data, size);
  CameraCalibration calibration;
  try {
    calibration = LoadCameraCalibration(path);
  } catch (const std::runtime_error&) {
    return 0;
  }
  if (!ValidateCameraCalibration(calibration).empty()) return 0;
  try {
    TagFrameLocalizer localizer(fuzz::FactoryTagMap(), fuzz::TagNodeParams().localizer, calibration);
    (void)localizer;
    fuzz::Reached("localizer");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
