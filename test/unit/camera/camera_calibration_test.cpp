// CameraCalibration: the shipped C920 files load, the four ROS distortion
// models are accepted with their coefficient counts, and bad values are
// named; the simulator's pinhole model refuses the models it cannot render.

#include "tag_amcl/camera/camera_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tag_amcl/camera/pinhole_camera_model.h"

namespace tag_amcl {
namespace {

const std::string kConfig = std::string(TAG_AMCL_SOURCE_DIR) + "/config/cameras/";

bool Mentions(const std::vector<std::string>& messages, const std::string& what) {
  for (const std::string& m : messages) {
    if (m.find(what) != std::string::npos) return true;
  }
  return false;
}

// Issue 14: a calibration of 100000 x 100000 pixels ended in std::bad_alloc.
TEST(CameraCalibrationTest, ImageSizesBeyondAnySensorAreRefused) {
  CameraCalibration c = LoadCameraCalibration(kConfig + "c920_1280x720.yaml");
  c.width = c.height = 100000;
  EXPECT_TRUE(Mentions(ValidateCameraCalibration(c), "(100000x100000) must be 1 to 16384 a side"));
  c.width = c.height = kMaxCameraSide;
  EXPECT_TRUE(ValidateCameraCalibration(c).empty());
}

// Issue 14: absurd intrinsics (a typo, another camera's file) were accepted.
TEST(CameraCalibrationTest, ImplausibleIntrinsicsAreRefused) {
  const CameraCalibration good = LoadCameraCalibration(kConfig + "c920_1280x720.yaml");
  CameraCalibration c = good;
  c.K(0, 0) = 1e9;
  EXPECT_TRUE(Mentions(ValidateCameraCalibration(c), "focal length 1e+09 px is implausible for a 1280x720 image"))
      << ValidateCameraCalibration(c).front();
  c = good;
  c.K(1, 1) = 2.0;  // 0.0016 image widths
  EXPECT_TRUE(Mentions(ValidateCameraCalibration(c), "implausible"));
  c = good;
  c.K(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(Mentions(ValidateCameraCalibration(c), "camera_matrix must be finite"));
  c = good;
  c.K(0, 2) = 50000.0;
  EXPECT_TRUE(Mentions(ValidateCameraCalibration(c), "principal point"));
  c = good;
  c.K(0, 0) = c.K(1, 1) = 0.32 * 1280;  // a 180 deg fisheye
  EXPECT_TRUE(ValidateCameraCalibration(c).empty());
}

TEST(CameraCalibrationTest, ShippedC920FilesLoad) {
  for (const char* file : {"c920_1280x720.yaml", "c920_1920x1080.yaml"}) {
    const CameraCalibration c = LoadCameraCalibration(kConfig + file);
    EXPECT_EQ(c.distortion_model, "plumb_bob") << file;
    EXPECT_EQ(c.D.size(), 5u) << file;
    EXPECT_TRUE(ValidateCameraCalibration(c).empty()) << file;
  }
}

TEST(CameraCalibrationTest, DistortionModelsAndTheirCoefficientCounts) {
  EXPECT_EQ(MaxDistortionCoefficients("plumb_bob"), 5);
  EXPECT_EQ(MaxDistortionCoefficients("rational_polynomial"), 8);
  EXPECT_EQ(MaxDistortionCoefficients("equidistant"), 4);
  EXPECT_EQ(MaxDistortionCoefficients("none"), 0);
  EXPECT_EQ(MaxDistortionCoefficients("fisheye"), -1);

  CameraCalibration c = LoadCameraCalibration(kConfig + "c920_1280x720.yaml");
  c.distortion_model = "rational_polynomial";
  c.D.assign(8, 0.01);
  EXPECT_TRUE(ValidateCameraCalibration(c).empty());
  c.D.assign(9, 0.01);
  EXPECT_TRUE(Mentions(ValidateCameraCalibration(c), "distortion_coefficients has 9 numbers; rational_polynomial takes at most 8"));
  c.distortion_model = "equidistant";
  c.D.assign(4, 0.01);
  EXPECT_TRUE(ValidateCameraCalibration(c).empty());
  c.D.assign(5, 0.01);
  EXPECT_TRUE(Mentions(ValidateCameraCalibration(c), "equidistant takes at most 4"));
  c.distortion_model = "none";
  c.D.clear();
  EXPECT_TRUE(ValidateCameraCalibration(c).empty());
  c.distortion_model = "kannala";
  EXPECT_TRUE(Mentions(ValidateCameraCalibration(c), "distortion_model 'kannala' is not supported"));
  c.distortion_model = "plumb_bob";
  c.D = {0.1, NAN};
  EXPECT_TRUE(Mentions(ValidateCameraCalibration(c), "distortion_coefficients must be finite"));
}

TEST(CameraCalibrationTest, PinholeModelRendersPlumbBobAndNoneOnly) {
  CameraCalibration c = LoadCameraCalibration(kConfig + "c920_1280x720.yaml");
  EXPECT_NO_THROW(PinholeCameraModel{c});
  c.distortion_model = "equidistant";
  c.D.assign(4, 0.0);
  EXPECT_THROW(PinholeCameraModel{c}, std::invalid_argument);
  c.distortion_model = "rational_polynomial";
  c.D.assign(8, 0.0);
  EXPECT_THROW(PinholeCameraModel{c}, std::invalid_argument);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
