#pragma once
// Vertical edges of the world (corners, door frames, where paints meet) in an
// omnicamera image, as azimuths from the camera's position in base_link axes,
// strongest first. An image of another size or type than the calibration's
// is refused (std::invalid_argument). Keeps scratch storage between calls:
// one detector per thread.
//
// The second paper's radial line detector (Siemiątkowska §3, Fig. 6): Sobel gradients, a threshold on
// their magnitude, and a Hough transform restricted to the lines through the
// image centre. A vertical world line is a radial image line (the mirror's
// axis is vertical), and the lines through one fixed point have a single
// parameter, the azimuth, so the Hough accumulator is one-dimensional: an
// edge pixel whose gradient runs across the radial line through it votes for
// that line's azimuth with its gradient magnitude.
//
// Everything that depends only on the calibration (each pixel's azimuth,
// elevation and the image direction of a vertical line through it, from the
// unified model's unproject/project, so distortion is handled) is tabulated
// once in the constructor; detect() reads the table.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/camera/omni_camera_model.h"

namespace tag_amcl {

struct VerticalEdgeDetectorParams {
  // Pixels used: inside the calibrated annulus shrunk by `annulus_margin`
  // (the robot's own disc and the mirror rim are circles with strong radial
  // gradients) and seeing between these elevations (rad, above the horizon
  // of the mirror's focus > 0): low down the image shows the floor.
  double annulus_margin = 4.0;    // px
  double min_elevation = -0.6;    // rad (-34 deg: the floor about 0.9 m away for a focus 0.6 m up)
  double max_elevation = 1.0;     // rad (the annulus usually ends first)
  double gradient_threshold = 40.0;  // Sobel 3x3 magnitude on 8-bit grey (the paper's threshold step)
  // A pixel votes only when its gradient is across the vertical line through
  // it: |cos(gradient, line direction)| <= max_along_cos.
  double max_along_cos = 0.25;
  double azimuth_resolution = 0.25 * M_PI / 180.0;  // rad, accumulator bin
  double peak_window = 0.75 * M_PI / 180.0;  // rad, half-width summed around a peak (azimuth, support)
  double min_separation = 1.0 * M_PI / 180.0;  // rad, two edges closer than this are one
  // An edge must cover this fraction of the band's radial extent at its
  // azimuth (the confidence below); isolated texture does not.
  double min_confidence = 0.25;
  int max_edges = 64;
};

std::vector<std::string> ValidateVerticalEdgeDetectorParams(const VerticalEdgeDetectorParams& params,
                                                            const std::string& prefix = "edges.");

struct VerticalEdgeBearing {
  double azimuth = 0.0;     // rad, direction from the camera, in base_link axes
  double confidence = 0.0;  // fraction of the band's radial extent covered by edge pixels, [0, 1]
  double strength = 0.0;    // summed gradient magnitude of its votes
};

class VerticalEdgeDetector {
 public:
  // `omnicam_in_base`: the mirror's focus in base_link (its axis must be
  // vertical, so x, y, yaw are all that matter). Throws std::invalid_argument
  // on bad parameters or a band that holds no pixel.
  VerticalEdgeDetector(const VerticalEdgeDetectorParams& params, const OmniCameraModel& model,
                       const Pose2& omnicam_in_base);

  // Edges of one image (mono8 or bgr8 of the calibrated size), strongest
  // first. Throws std::invalid_argument for an image of another size or type.
  void detect(const cv::Mat& image, std::vector<VerticalEdgeBearing>* edges);

  // Where the bearings start: the camera's position in base_link.
  double cameraX() const { return omnicam_in_base_.x; }
  double cameraY() const { return omnicam_in_base_.y; }
  const Pose2& omnicamInBase() const { return omnicam_in_base_; }
  const VerticalEdgeDetectorParams& params() const { return params_; }
  size_t bandPixels() const { return table_.size(); }

 private:
  struct PixelEntry {
    int offset;        // into the ROI's gradient images
    int bin;           // azimuth bin
    int radius;        // px from the centre, minus radius_lo_
    float line_u, line_v;  // unit image direction of the vertical line through the pixel
    float azimuth;     // rad, in omnicam_link
  };

  const VerticalEdgeDetectorParams params_;
  const OmniCameraCalibration calibration_;
  const Pose2 omnicam_in_base_;
  cv::Rect roi_;
  int n_bins_ = 0;
  int radius_lo_ = 0, radius_extent_ = 0;
  std::vector<PixelEntry> table_;        // in image order
  std::vector<int> by_bin_, bin_start_;  // table indices grouped by bin
  std::vector<int> band_radii_;          // per bin: radial extent (px) of the band at that azimuth
  // Per call.
  cv::Mat gray_, grad_u_, grad_v_;
  std::vector<float> votes_;   // per table entry: gradient magnitude, 0 if no vote
  std::vector<double> histogram_, window_sum_;
  std::vector<int> peaks_;
  std::vector<unsigned char> covered_;
};

}  // namespace tag_amcl
