#include "tag_amcl/tags/apriltag_detector.h"

#include <Eigen/Geometry>
#include <apriltag/apriltag.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"
#include "tag_amcl/tags/tag_family.h"
#include "tag_amcl/tags/tag_map.h"

namespace tag_amcl {
namespace {

// libapriltag's coordinates put the centre of pixel (u, v) at (u + 0.5, v + 0.5)
// (AprilRobotics/apriltag issue #121); ours at (u, v).
constexpr double kApriltagPixelOffset = 0.5;

// Where the quad's diagonals cross: the image of the tag's centre.
Eigen::Vector2d DiagonalCrossing(const std::array<Eigen::Vector2d, 4>& c) {
  const Eigen::Vector3d a = Eigen::Vector3d(c[0].x(), c[0].y(), 1).cross(Eigen::Vector3d(c[2].x(), c[2].y(), 1));
  const Eigen::Vector3d b = Eigen::Vector3d(c[1].x(), c[1].y(), 1).cross(Eigen::Vector3d(c[3].x(), c[3].y(), 1));
  const Eigen::Vector3d x = a.cross(b);
  return Eigen::Vector2d(x.x() / x.z(), x.y() / x.z());
}

}  // namespace

std::vector<std::string> ValidateAprilTagDetectorParams(const AprilTagDetectorParams& p) {
  std::vector<std::string> errors;
  const std::string prefix = "detector.";
  if (!IsKnownTagFamily(p.family) || !TagFamily::IsKnown(p.family)) {
    std::string known;
    for (const std::string& f : KnownTagFamilies()) known += (known.empty() ? "" : ", ") + f;
    errors.push_back(prefix + "family ('" + p.family + "') must be one of " + known);
  }
  if (!std::isfinite(p.quad_decimate) || p.quad_decimate < 1.0) {
    errors.push_back(prefix + "quad_decimate (" + FormatNumber(p.quad_decimate) + ") must be >= 1");
  }
  if (!std::isfinite(p.quad_sigma)) {
    errors.push_back(prefix + "quad_sigma (" + FormatNumber(p.quad_sigma) + ") must be finite");
  }
  if (p.nthreads < 1) {
    errors.push_back(prefix + "nthreads (" + std::to_string(p.nthreads) + ") must be >= 1");
  }
  if (!std::isfinite(p.decode_sharpening) || p.decode_sharpening < 0.0) {
    errors.push_back(prefix + "decode_sharpening (" + FormatNumber(p.decode_sharpening) + ") must be >= 0");
  }
  if (p.max_hamming < 0 || p.max_hamming > 3) {
    errors.push_back(prefix + "max_hamming (" + std::to_string(p.max_hamming) + ") must be in [0, 3]");
  }
  if (!std::isfinite(p.min_decision_margin) || p.min_decision_margin < 0.0) {
    errors.push_back(prefix + "min_decision_margin (" + FormatNumber(p.min_decision_margin) +
                     ") must be >= 0");
  }
  if (p.refine_corners) {
    for (const std::string& e : ValidateTagCornerRefinerParams(p.corner_refinement)) errors.push_back(prefix + e);
  }
  return errors;
}

struct AprilTagDetector::Impl {
  AprilTagDetectorParams params;
  // The detector borrows the family, which must outlive it: ~Impl destroys
  // the detector before the members go.
  std::unique_ptr<TagFamily> family;
  apriltag_detector_t* detector = nullptr;
  std::unique_ptr<TagCornerRefiner> refiner;  // when refine_corners
  std::map<int, TagPattern> patterns;         // by id, drawn on first sight
  std::unique_ptr<LensDistortion> lens;       // null: undistorted images

  ~Impl() {
    if (detector) apriltag_detector_destroy(detector);
  }
};

AprilTagDetector::AprilTagDetector(const AprilTagDetectorParams& params) : impl_(new Impl) {
  ThrowIfInvalid("AprilTagDetector", ValidateAprilTagDetectorParams(params));
  impl_->params = params;
  impl_->family.reset(new TagFamily(params.family));
  impl_->detector = apriltag_detector_create();
  if (!impl_->family->raw() || !impl_->detector) {
    throw std::runtime_error("AprilTagDetector: libapriltag allocation failed");
  }
  // Decoding tables are built for max_hamming corrected bits only: fewer
  // bits, less memory and fewer false positives. (libapriltag takes the
  // family non-const but only reads it.)
  apriltag_detector_add_family_bits(impl_->detector, const_cast<apriltag_family_t*>(impl_->family->raw()),
                                    params.max_hamming);
  apriltag_detector_t* td = impl_->detector;
  td->quad_decimate = static_cast<float>(params.quad_decimate);
  td->quad_sigma = static_cast<float>(params.quad_sigma);
  td->nthreads = params.nthreads;
  td->refine_edges = params.refine_edges;
  td->decode_sharpening = params.decode_sharpening;
  if (params.refine_corners) impl_->refiner.reset(new TagCornerRefiner(params.corner_refinement));
}

AprilTagDetector::~AprilTagDetector() = default;
AprilTagDetector::AprilTagDetector(AprilTagDetector&&) noexcept = default;
AprilTagDetector& AprilTagDetector::operator=(AprilTagDetector&&) noexcept = default;

const AprilTagDetectorParams& AprilTagDetector::params() const { return impl_->params; }

void AprilTagDetector::setCalibration(const CameraCalibration& calibration) {
  impl_->lens.reset(new LensDistortion(calibration));
}

std::vector<TagDetection> AprilTagDetector::detect(const cv::Mat& gray8) {
  if (!impl_) throw std::logic_error("AprilTagDetector::detect on a moved-from detector");
  if (gray8.type() != CV_8UC1 || gray8.dims != 2) {
    throw std::invalid_argument("AprilTagDetector::detect: image must be 8-bit single-channel (CV_8UC1), got type " +
                                std::to_string(gray8.type()) + " with " + std::to_string(gray8.channels()) +
                                " channel(s)");
  }
  std::vector<TagDetection> out;
  if (gray8.empty()) return out;
  const AprilTagDetectorParams& p = impl_->params;
  // libapriltag 3.3 crashes (SIGSEGV / SIGFPE) on images only a few pixels
  // high after decimation; an image that small cannot hold a readable tag.
  if (gray8.cols < MinImageSide(p) || gray8.rows < MinImageSide(p)) return out;
  // A view of the caller's pixels. libapriltag only reads them, except that
  // without decimation it blurs (quad_sigma != 0) the image it was given in
  // place, then decodes the blurred pixels: it gets a copy then.
  cv::Mat copy;
  const cv::Mat* pixels = &gray8;
  if (p.quad_sigma != 0.0 && p.quad_decimate <= 1.0) {
    copy = gray8.clone();
    pixels = &copy;
  }
  image_u8_t image{pixels->cols, pixels->rows, static_cast<int32_t>(pixels->step[0]), pixels->data};
  zarray_t* detections = apriltag_detector_detect(impl_->detector, &image);
  for (int k = 0; k < zarray_size(detections); ++k) {
    apriltag_detection_t* d = nullptr;
    zarray_get(detections, k, &d);
    if (d->hamming > p.max_hamming || d->decision_margin < p.min_decision_margin) continue;
    TagDetection t;
    t.id = d->id;
    t.family = p.family;
    t.hamming = d->hamming;
    t.decision_margin = d->decision_margin;
    for (int c = 0; c < 4; ++c) {
      t.corners[c] = Eigen::Vector2d(d->p[c][0] - kApriltagPixelOffset, d->p[c][1] - kApriltagPixelOffset);
    }
    t.center = Eigen::Vector2d(d->c[0] - kApriltagPixelOffset, d->c[1] - kApriltagPixelOffset);
    if (impl_->refiner) {
      auto pattern = impl_->patterns.find(t.id);
      if (pattern == impl_->patterns.end()) {
        pattern = impl_->patterns.emplace(t.id, impl_->family->pattern(t.id)).first;
      }
      // The caller's pixels, never the blurred copy.
      t.corners_refined = impl_->refiner->refine(gray8, pattern->second, impl_->lens.get(), &t.corners);
      if (t.corners_refined) t.center = DiagonalCrossing(t.corners);
    }
    out.push_back(t);
  }
  apriltag_detections_destroy(detections);
  std::sort(out.begin(), out.end(), [](const TagDetection& a, const TagDetection& b) {
    return std::tie(a.family, a.id, a.center.x(), a.center.y()) <
           std::tie(b.family, b.id, b.center.x(), b.center.y());
  });
  return out;
}

}  // namespace tag_amcl
