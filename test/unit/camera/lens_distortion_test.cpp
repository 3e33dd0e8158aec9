// LensDistortion: for every distortion model camera_info names, projecting
// a ray and undistorting the pixel gives the ray back; a model with
// distortion moves off-centre pixels, "none" and all-zero coefficients do
// not (isPinhole); an invalid calibration is refused.

#include "tag_amcl/camera/lens_distortion.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace tag_amcl {
namespace {

CameraCalibration Calibration(const std::string& model, const std::vector<double>& d) {
  CameraCalibration c;
  c.width = 1280;
  c.height = 720;
  c.K << 906.0, 0.0, 641.7, 0.0, 905.3, 362.4, 0.0, 0.0, 1.0;
  c.distortion_model = model;
  c.D = d;
  return c;
}

TEST(LensDistortionTest, ProjectThenUndistortIsTheIdentityForEveryModel) {
  const std::vector<std::pair<std::string, std::vector<double>>> models = {
      {"none", {}},
      {"plumb_bob", {0.092, -0.201, 0.0006, -0.0009, 0.0}},
      {"rational_polynomial", {0.092, -0.201, 0.0006, -0.0009, 0.01, 0.02, -0.01, 0.005}},
      {"equidistant", {0.05, -0.02, 0.01, -0.003}}};
  const std::vector<cv::Point3d> rays = {{0.0, 0.0, 1.0}, {0.3, -0.2, 1.0}, {-0.6, 0.35, 1.0}, {0.65, 0.38, 1.0}};
  for (const auto& [model, d] : models) {
    const LensDistortion lens(Calibration(model, d));
    EXPECT_EQ(lens.isPinhole(), model == "none") << model;
    std::vector<cv::Point2d> pixels, back;
    lens.project(rays, &pixels);
    ASSERT_TRUE(lens.undistort(pixels, &back)) << model;
    double moved = 0.0;
    for (size_t i = 0; i < rays.size(); ++i) {
      EXPECT_NEAR(back[i].x, rays[i].x, 1e-9) << model << " ray " << i;
      EXPECT_NEAR(back[i].y, rays[i].y, 1e-9) << model << " ray " << i;
      const double pinhole_u = 906.0 * rays[i].x + 641.7, pinhole_v = 905.3 * rays[i].y + 362.4;
      moved = std::max(moved, std::hypot(pixels[i].x - pinhole_u, pixels[i].y - pinhole_v));
    }
    if (model == "none") {
      EXPECT_LT(moved, 1e-9);
    } else {
      EXPECT_GT(moved, 1.0) << model << ": distortion moves the image corner by pixels";
    }
    std::vector<cv::Point3f> rays_f = {{0.3f, -0.2f, 1.0f}};
    std::vector<cv::Point2f> pixels_f;
    lens.project(rays_f, &pixels_f);
    EXPECT_NEAR(pixels_f[0].x, pixels[1].x, 1e-3) << model;
  }
}

TEST(LensDistortionTest, ZeroCoefficientsArePinholeAndBadCalibrationsAreRefused) {
  EXPECT_TRUE(LensDistortion(Calibration("plumb_bob", {0, 0, 0, 0, 0})).isPinhole());
  CameraCalibration bad = Calibration("plumb_bob", {0.1, 0, 0, 0, 0});
  bad.K(0, 0) = 0.0;
  EXPECT_THROW(LensDistortion{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
