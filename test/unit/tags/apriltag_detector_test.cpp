// AprilTagDetector: the AprilRobotics test photos against their reference
// corners, rendered and drawn tags for the conventions (pixel centres, corner
// order, sorting), family selection, the hamming and margin filters, and the
// refusals (bad parameters, images that are not 8-bit gray).

#include "tag_amcl/tags/apriltag_detector.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tag_amcl/tags/tag_map.h"
#include "testing/shared_data.h"
#include "unit/tags/rendered_tag_scene.h"

namespace tag_amcl {
namespace {

bool Mentions(const std::vector<std::string>& messages, const std::string& what) {
  for (const std::string& m : messages) {
    if (m.find(what) != std::string::npos) return true;
  }
  return false;
}

struct Reference {
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners;  // libapriltag's convention (pixel centres at +0.5)
};

std::vector<Reference> ReadReference(const std::string& path) {
  std::vector<Reference> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    Reference r;
    double c[8];
    const int n = std::sscanf(line.c_str(), "%d, (%lf %lf), (%lf %lf), (%lf %lf), (%lf %lf)", &r.id, &c[0], &c[1],
                              &c[2], &c[3], &c[4], &c[5], &c[6], &c[7]);
    EXPECT_EQ(n, 9) << path << ": " << line;
    for (int k = 0; k < 4; ++k) r.corners[k] = Eigen::Vector2d(c[2 * k], c[2 * k + 1]);
    out.push_back(r);
  }
  return out;
}

// The AprilRobotics test photos (NASA Swarmathon): every reference
// detection found with the same id and all four corners within 1 px, no
// other detection. The references are that detector's own output with
// quad_decimate 1 and refine_edges off (and its default of 2 corrected
// bits, no blur, no margin filter), in libapriltag's pixel convention: ours
// + 0.5.
TEST(AprilTagDetectorTest, UpstreamPhotosMatchTheirReferenceCorners) {
  AprilTagDetectorParams params;
  params.quad_decimate = 1.0;
  params.quad_sigma = 0.0;  // libapriltag's default
  params.refine_edges = false;
  params.max_hamming = 2;
  params.min_decision_margin = 0.0;
  params.nthreads = 2;
  // The references are libapriltag's corners: compare libapriltag's (the
  // pattern alignment moves them by up to 1.3 px on these small JPEG tags;
  // its accuracy is tested against rendered truth, tag_corner_refiner_test).
  params.refine_corners = false;
  AprilTagDetector detector(params);
  for (const char* stem : {"33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c", "34139872896_defdb2f8d9_c"}) {
    const std::string base = testing::SharedDataFile(std::string("apriltag/apriltag_upstream/") + stem);
    TAG_AMCL_SKIP_IF_MISSING(base + ".jpg");
    TAG_AMCL_SKIP_IF_MISSING(base + ".txt");
    const cv::Mat gray = cv::imread(base + ".jpg", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty()) << base << ".jpg";
    const std::vector<Reference> reference = ReadReference(base + ".txt");
    ASSERT_FALSE(reference.empty());
    const std::vector<TagDetection> detections = detector.detect(gray);
    std::vector<bool> used(detections.size(), false);
    double worst = 0.0;
    for (const Reference& r : reference) {
      int best = -1;
      double best_error = 1e9;
      for (size_t k = 0; k < detections.size(); ++k) {
        if (used[k] || detections[k].id != r.id) continue;
        double error = 0.0;
        for (int c = 0; c < 4; ++c) {
          error = std::max(error, (detections[k].corners[c] + Eigen::Vector2d(0.5, 0.5) - r.corners[c]).norm());
        }
        if (error < best_error) {
          best_error = error;
          best = static_cast<int>(k);
        }
      }
      ASSERT_GE(best, 0) << stem << ": no detection of id " << r.id << " left for reference corner ("
                         << r.corners[0].transpose() << ")";
      EXPECT_LT(best_error, 1.0) << stem << ": reference at (" << r.corners[0].transpose() << ")";
      used[best] = true;
      worst = std::max(worst, best_error);
    }
    EXPECT_EQ(detections.size(), reference.size()) << stem;
    std::printf("%s: %zu of %zu reference detections matched, worst corner %.4f px\n", stem, reference.size(),
                detections.size(), worst);
  }
}

// A rendered tag's corners sit where the camera model projects the tag's
// corners, in the OpenCV pixel convention and libapriltag's order
// (bottom-left, bottom-right, top-right, top-left of the printed tag).
TEST(AprilTagDetectorTest, RenderedCornersInOpenCvConventionAndOrder) {
  testing::RenderedTagScene scene({testing::Tag(7, Pose3{0.0, 0.2, 0.5, 0.0, 0.0, 0.0}),
                                   testing::Tag(3, Pose3{0.0, -0.5, 0.4, 0.0, 0.0, 0.0})});
  const Pose2 base(1.6, 0.1, M_PI - 0.1);
  const cv::Mat image = scene.render(base, 0);
  AprilTagDetectorParams params;
  params.quad_decimate = 1.0;
  params.quad_sigma = 0.0;  // undecimated, libapriltag refines on the blurred pixels
  AprilTagDetector detector(params);
  detector.setCalibration(scene.calibration());
  const std::vector<TagDetection> detections = detector.detect(image);
  ASSERT_EQ(detections.size(), 2u);
  EXPECT_EQ(detections[0].id, 3);  // sorted by id
  EXPECT_EQ(detections[1].id, 7);
  const Eigen::Isometry3d map_in_optical = (ToIsometry3(base) * testing::C920OpticalInBase()).inverse();
  for (const TagDetection& d : detections) {
    EXPECT_EQ(d.family, "tag36h11");
    EXPECT_EQ(d.hamming, 0);
    EXPECT_GT(d.decision_margin, 50.0);
    const WorldTag& tag = scene.world().tags()[d.id == 7 ? 0 : 1];
    const auto corners = tag.cornersInMap();
    Eigen::Vector2d mean_error = Eigen::Vector2d::Zero();
    for (int c = 0; c < 4; ++c) {
      Eigen::Vector2d expected;
      ASSERT_TRUE(scene.renderer().model().project(map_in_optical * corners[c], &expected));
      EXPECT_LT((d.corners[c] - expected).norm(), 0.3) << "tag " << d.id << " corner " << c;
      mean_error += (d.corners[c] - expected) / 4.0;
    }
    // A 0.5 px convention slip would show as a common shift.
    EXPECT_LT(mean_error.norm(), 0.25) << "tag " << d.id;
    // libapriltag's centre is the quad's diagonal intersection (its
    // homography at the tag centre), not the projected 3D centre.
    Eigen::Vector2d p[4];
    for (int c = 0; c < 4; ++c) scene.renderer().model().project(map_in_optical * corners[c], &p[c]);
    const Eigen::Vector2d d1 = p[2] - p[0], d2 = p[3] - p[1], r = p[1] - p[0];
    const double along = (r.x() * d2.y() - r.y() * d2.x()) / (d1.x() * d2.y() - d1.y() * d2.x());
    EXPECT_LT((d.center - (p[0] + along * d1)).norm(), 0.3) << "tag " << d.id;
  }
}

// Every known family: a detector finds the tags of its own family only.
TEST(AprilTagDetectorTest, FindsOnlyItsOwnFamily) {
  std::vector<WorldTagParams> tags;
  const std::vector<std::string>& families = KnownTagFamilies();
  for (size_t k = 0; k < families.size(); ++k) {
    tags.push_back(testing::Tag(static_cast<int>(k + 1), Pose3{0.0, 0.9 - 0.6 * k, 0.45, 0.0, 0.0, 0.0}, 0.16,
                                families[k]));
  }
  testing::RenderedTagScene scene(tags);
  const cv::Mat image = scene.render(Pose2(2.0, 0.0, M_PI), 3);
  for (size_t k = 0; k < families.size(); ++k) {
    AprilTagDetectorParams params;
    params.family = families[k];
    AprilTagDetector detector(params);
    const std::vector<TagDetection> detections = detector.detect(image);
    ASSERT_EQ(detections.size(), 1u) << families[k];
    EXPECT_EQ(detections[0].family, families[k]);
    EXPECT_EQ(detections[0].id, static_cast<int>(k + 1)) << families[k];
  }
}

// Flipped data bits: dropped unless max_hamming allows them, and reported.
TEST(AprilTagDetectorTest, HammingFilter) {
  // Cells (col, row) inside tag36h11's data area (cells 2..7 of 10).
  const cv::Mat clean = testing::DrawTag("tag36h11", 5, 12);
  const cv::Mat one_bit = testing::DrawTag("tag36h11", 5, 12, {{4, 4}});
  const cv::Mat two_bits = testing::DrawTag("tag36h11", 5, 12, {{4, 4}, {6, 3}});
  const cv::Mat flipped[] = {clean, one_bit, two_bits};  // [k]: k bits flipped
  for (int max_hamming = 0; max_hamming <= 2; ++max_hamming) {
    AprilTagDetectorParams params;
    params.max_hamming = max_hamming;
    AprilTagDetector detector(params);
    // Found with max_hamming flipped bits, and that many reported...
    const auto found = detector.detect(flipped[max_hamming]);
    ASSERT_EQ(found.size(), 1u) << "max_hamming " << max_hamming;
    EXPECT_EQ(found[0].id, 5) << "max_hamming " << max_hamming;
    EXPECT_EQ(found[0].hamming, max_hamming);
    // ... but not with one more.
    if (max_hamming < 2) EXPECT_TRUE(detector.detect(flipped[max_hamming + 1]).empty()) << "max_hamming " << max_hamming;
  }
}

// Detections below min_decision_margin are dropped, the others kept.
TEST(AprilTagDetectorTest, DecisionMarginFilter) {
  const cv::Mat low_contrast = testing::DrawTag("tag36h11", 9, 12, {}, 140, 110);
  AprilTagDetectorParams params;
  params.min_decision_margin = 0.0;
  const auto all = AprilTagDetector(params).detect(low_contrast);
  ASSERT_EQ(all.size(), 1u);
  const double margin = all[0].decision_margin;
  EXPECT_GT(margin, 0.0);
  const auto high = AprilTagDetector(params).detect(testing::DrawTag("tag36h11", 9, 12));
  ASSERT_EQ(high.size(), 1u);
  EXPECT_GT(high[0].decision_margin, margin);  // margin grows with contrast
  params.min_decision_margin = margin - 0.5;
  EXPECT_EQ(AprilTagDetector(params).detect(low_contrast).size(), 1u);
  params.min_decision_margin = margin + 0.5;
  EXPECT_TRUE(AprilTagDetector(params).detect(low_contrast).empty());
}

TEST(AprilTagDetectorTest, RefusesImagesThatAreNot8BitGray) {
  AprilTagDetector detector{AprilTagDetectorParams{}};
  const cv::Mat gray = testing::DrawTag("tag36h11", 1, 10);
  cv::Mat color, wide, real;
  cv::cvtColor(gray, color, cv::COLOR_GRAY2BGR);
  gray.convertTo(wide, CV_16UC1, 256.0);
  gray.convertTo(real, CV_32FC1);
  EXPECT_THROW(detector.detect(color), std::invalid_argument);
  EXPECT_THROW(detector.detect(wide), std::invalid_argument);
  EXPECT_THROW(detector.detect(real), std::invalid_argument);
  EXPECT_TRUE(detector.detect(cv::Mat(0, 0, CV_8UC1)).empty());
  // A view into a larger image (row stride != width) is fine.
  cv::Mat big(gray.rows + 20, gray.cols + 40, CV_8UC1, cv::Scalar(128));
  gray.copyTo(big(cv::Rect(20, 10, gray.cols, gray.rows)));
  const cv::Mat view = big(cv::Rect(20, 10, gray.cols, gray.rows));
  const auto in_view = detector.detect(view);
  const auto in_copy = detector.detect(gray);
  ASSERT_EQ(in_view.size(), 1u);
  ASSERT_EQ(in_copy.size(), 1u);
  EXPECT_LT((in_view[0].corners[0] - in_copy[0].corners[0]).norm(), 1e-9);
}

// Issue 14: a 1x1 frame killed tag_localizer_node (libapriltag 3.3 crashes on
// images a few pixels high after decimation). Every small size, each
// decimation, with 1 and 4 threads: no detection, no crash.
TEST(AprilTagDetectorTest, TinyImagesGiveNoDetectionAndNoCrash) {
  for (double decimate : {1.0, 2.0, 3.0, 4.0}) {
    for (int threads : {1, 4}) {
      AprilTagDetectorParams params;
      params.quad_decimate = decimate;
      params.nthreads = threads;
      AprilTagDetector detector(params);
      const int min_side = MinImageSide(params);
      EXPECT_EQ(min_side, static_cast<int>(16 * decimate));
      for (int w : {1, 2, 3, 5, 8, min_side - 1, min_side, 640}) {
        for (int h : {1, 2, 3, 5, 8, min_side - 1, min_side}) {
          EXPECT_TRUE(detector.detect(cv::Mat(h, w, CV_8UC1, cv::Scalar(128))).empty()) << w << "x" << h;
        }
      }
    }
  }
}

// libapriltag blurs an undecimated input in place when quad_sigma != 0 (and
// then decodes the blurred pixels): the caller's image must stay as it was,
// and repeated calls on it must keep finding the tag with the same margin.
TEST(AprilTagDetectorTest, NeverModifiesTheImage) {
  testing::RenderedTagScene scene({testing::Tag(6, Pose3{0.0, 0.0, 0.45, 0.0, 0.0, 0.0})});
  const cv::Mat image = scene.render(Pose2(2.0, 0.0, M_PI), 2);
  const cv::Mat original = image.clone();
  for (double sigma : {0.8, -0.8}) {
    for (double decimate : {1.0, 2.0}) {
      AprilTagDetectorParams params;
      params.quad_decimate = decimate;
      params.quad_sigma = sigma;
      params.min_decision_margin = 0.0;
      AprilTagDetector detector(params);
      const auto first = detector.detect(image);
      ASSERT_EQ(first.size(), 1u) << "sigma " << sigma << " decimate " << decimate;
      for (int k = 0; k < 5; ++k) {
        const auto again = detector.detect(image);
        ASSERT_EQ(again.size(), 1u);
        EXPECT_DOUBLE_EQ(again[0].decision_margin, first[0].decision_margin);
      }
      EXPECT_EQ(cv::norm(image, original, cv::NORM_INF), 0.0) << "sigma " << sigma << " decimate " << decimate;
    }
  }
}

TEST(AprilTagDetectorTest, RefusesBadParameters) {
  EXPECT_TRUE(ValidateAprilTagDetectorParams(AprilTagDetectorParams{}).empty());
  auto errors_of = [](auto change) {
    AprilTagDetectorParams p;
    change(p);
    return ValidateAprilTagDetectorParams(p);
  };
  EXPECT_TRUE(Mentions(errors_of([](auto& p) { p.family = "tag99h9"; }), "detector.family ('tag99h9')"));
  EXPECT_TRUE(Mentions(errors_of([](auto& p) { p.quad_decimate = 0.5; }), "detector.quad_decimate (0.5) must be >= 1"));
  EXPECT_TRUE(Mentions(errors_of([](auto& p) { p.quad_decimate = NAN; }), "detector.quad_decimate"));
  EXPECT_TRUE(Mentions(errors_of([](auto& p) { p.quad_sigma = INFINITY; }), "detector.quad_sigma"));
  EXPECT_TRUE(Mentions(errors_of([](auto& p) { p.nthreads = 0; }), "detector.nthreads (0) must be >= 1"));
  EXPECT_TRUE(Mentions(errors_of([](auto& p) { p.decode_sharpening = -1; }), "detector.decode_sharpening (-1)"));
  EXPECT_TRUE(Mentions(errors_of([](auto& p) { p.max_hamming = 4; }), "detector.max_hamming (4) must be in [0, 3]"));
  EXPECT_TRUE(Mentions(errors_of([](auto& p) { p.min_decision_margin = -3; }), "detector.min_decision_margin (-3)"));
  AprilTagDetectorParams bad;
  bad.nthreads = -1;
  bad.family = "nope";
  try {
    AprilTagDetector detector(bad);
    FAIL() << "constructed with bad parameters";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("detector.nthreads (-1)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("detector.family ('nope')"), std::string::npos) << e.what();
  }
}

TEST(AprilTagDetectorTest, MovesAndKeepsItsParameters) {
  AprilTagDetectorParams params;
  params.family = "tag25h9";
  params.quad_decimate = 1.5;
  AprilTagDetector a(params);
  AprilTagDetector b(std::move(a));
  EXPECT_EQ(b.params().family, "tag25h9");
  EXPECT_DOUBLE_EQ(b.params().quad_decimate, 1.5);
  const auto found = b.detect(testing::DrawTag("tag25h9", 4, 12));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 4);
  AprilTagDetector c{AprilTagDetectorParams{}};
  c = std::move(b);
  EXPECT_EQ(c.params().family, "tag25h9");
  EXPECT_EQ(c.detect(testing::DrawTag("tag25h9", 4, 12)).size(), 1u);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
