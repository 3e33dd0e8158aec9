#pragma once
// A central catadioptric camera (a camera looking up into a hyperbolic
// mirror, as on the second paper's Elektron robot) in the unified sphere
// model (Geyer & Daniilidis 2000; Mei & Rives, ICRA 2007): a point is
// projected onto the unit sphere around the mirror's focus, then from a
// point xi above the sphere's centre onto the image plane, with generalised
// focal lengths (gamma) and an optional radial-tangential distortion.
//
// Frames: `omnicam_link` sits at the mirror's focus with base_link's axes
// (x forward, y left, z up: the mirror axis). The image is the view from
// above: the image centre sees straight down, forward is to the right
// (+u) and left is up (-v), so an object at azimuth a (counter-clockwise
// from x) lies on the radial line at image angle atan2(cy - v, u - cx) = a.
// Vertical lines of the world are radial lines of the image.
//
// For a hyperbolic mirror with foci distance d and latus rectum 4p
// (Mei & Rives, table 1): xi = d / sqrt(d^2 + 4p^2), and
// gamma = f * 2p / sqrt(d^2 + 4p^2) for a camera of focal length f (px).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace tag_amcl {

struct OmniCameraCalibration {
  std::string camera_name = "omnicam";
  std::string model = "unified";
  int width = 640;
  int height = 480;
  double xi = 0.9;
  double gamma_x = 153.0, gamma_y = 153.0;  // px
  double cx = 320.0, cy = 240.0;            // px, the mirror axis in the image
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0;  // distortion of the unit-plane point
  // The usable annulus around (cx, cy): inside r_min the camera sees
  // itself, outside r_max the mirror's rim.
  double r_min = 40.0, r_max = 230.0;  // px
  // Mirror, when given (> 0): xi and gamma must agree with it.
  double mirror_foci_distance = 0.0;  // m (d)
  double mirror_latus_rectum = 0.0;   // m (4p)
  double camera_focal_length = 0.0;   // px (f)
};

std::vector<std::string> ValidateOmniCameraCalibration(const OmniCameraCalibration& calibration);

// Throws std::runtime_error with one line naming the file and the field.
OmniCameraCalibration LoadOmniCameraCalibration(const std::string& yaml_path);

class OmniCameraModel {
 public:
  OmniCameraModel() = default;
  explicit OmniCameraModel(const OmniCameraCalibration& calibration);

  const OmniCameraCalibration& calibration() const { return c_; }

  // Point in omnicam_link -> pixel; false at the sphere's blind pole.
  bool project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const;
  // Pixel -> unit ray in omnicam_link; false where the model has no ray.
  bool unproject(double u, double v, Eigen::Vector3d* ray) const;
  bool inAnnulus(double u, double v) const;
  // Azimuth (rad, counter-clockwise from omnicam_link's x) of the radial
  // line through a pixel; exact for gamma_x = gamma_y without distortion.
  double azimuthOfPixel(double u, double v) const;

 private:
  OmniCameraCalibration c_;
};

}  // namespace tag_amcl
