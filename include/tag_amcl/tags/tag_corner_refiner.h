#pragma once
// Sub-pixel corners of a decoded tag by aligning the tag's known pattern to
// the image (photometric refinement), in raw pixels (OpenCV's convention).
// When it refuses (reasons at the end), the caller's corners are left as
// they were. Caches templates: not thread-safe, one refiner per thread.
//
// libapriltag fits each of the quad's
// four edges to the gradient along that edge only; once the id is known,
// every black/white boundary of the printed pattern (border and data bits:
// for tag36h11 several times the outer square's perimeter) says where the
// tag is. The pattern, rendered as a slightly blurred template, is aligned
// to the image by inverse-compositional Gauss-Newton on a homography warp
// (Baker & Matthews 2004), with the image's gain and offset fitted in
// closed form at every step; it starts from libapriltag's corners, and the
// refined corners are the border square's corners through the aligned warp.
// The template's gradients and Hessian depend on the pattern and scale
// only, so they are computed once per (id, pixels per cell) and cached.
//
// With lens distortion, the alignment runs in undistorted ("ideal") pixel
// coordinates, where a plane's image is a homography: the tag's
// neighbourhood is resampled there first and the corners are distorted back.
//
// The alignment is refused (the caller keeps libapriltag's corners) when the
// tag is too small to carry more than its four edges, the template leaves
// the image, the pattern's correlation with the image is low (a partly
// hidden or smeared tag, or the wrong id), it does not converge, or a corner
// moves farther than `max_corner_shift_px`.

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "tag_amcl/camera/lens_distortion.h"
#include "tag_amcl/tags/tag_pattern.h"

namespace tag_amcl {

struct TagCornerRefinerParams {
  // Template pixels per cell of the tag's grid: about the tag's resolution
  // in the image, clamped to [min, max] (more costs time, not accuracy).
  int min_pixels_per_cell = 4;
  int max_pixels_per_cell = 8;
  // Tags whose shortest edge is below this many image pixels keep their
  // libapriltag corners (cells of 1.5 px: the pattern is no longer
  // resolved). Refining down to it matters most for far oblique tags.
  double min_edge_px = 12.0;
  // Gauss-Newton iterations, and the corner motion (px) of one step below
  // which the alignment has converged.
  int max_iterations = 20;
  double convergence_px = 0.005;
  // Blur of the template (sigma in template pixels): the image's own blur
  // and the basin of convergence (libapriltag's corners are within ~1 px).
  double template_blur = 1.0;
  // Refusals: correlation coefficient between the aligned template and the
  // image below this; any corner moved more than this (px).
  double min_correlation = 0.8;
  double max_corner_shift_px = 2.0;
};

std::vector<std::string> ValidateTagCornerRefinerParams(const TagCornerRefinerParams& params);

// libapriltag's corner i (apriltag_detector.h) is the border square's
// corner at (kBorderCornerCell[i][0], kBorderCornerCell[i][1]) * width_at_border
// cells from the square's top-left, as printed (TagPattern, rows down).
constexpr int kBorderCornerCell[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};

class TagCornerRefiner {
 public:
  // Throws std::invalid_argument with the validation messages.
  explicit TagCornerRefiner(const TagCornerRefinerParams& params);
  ~TagCornerRefiner();
  TagCornerRefiner(TagCornerRefiner&&) noexcept;
  TagCornerRefiner& operator=(TagCornerRefiner&&) noexcept;

  // `gray8` CV_8UC1 raw image of the camera whose lens is `lens` (null: no
  // distortion); `corners` libapriltag's corners of the tag printed as
  // `pattern` (TagFamily::pattern), raw pixels in OpenCV's convention,
  // refined in place on success. Returns false, corners unchanged and
  // why_not set, on a refusal (see above). Not thread-safe (template cache).
  bool refine(const cv::Mat& gray8, const TagPattern& pattern, const LensDistortion* lens,
              std::array<Eigen::Vector2d, 4>* corners, std::string* why_not = nullptr);

  const TagCornerRefinerParams& params() const { return params_; }

  struct Template;  // gradients and Hessian of one pattern at one scale

 private:
  // The template of `pattern` at `pixels_per_cell`, blurred by `blur`
  // template pixels (rounded to 1/20).
  const Template& templateFor(const TagPattern& pattern, int pixels_per_cell, double blur);

  TagCornerRefinerParams params_;
  std::map<std::tuple<std::string, int, int, int>, std::unique_ptr<Template>> templates_;
};

}  // namespace tag_amcl
