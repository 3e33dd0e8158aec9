// The exact distance transform against OpenCV's (DIST_L2, DIST_MASK_PRECISE),
// which the likelihood field used before: the same floats, cell for cell.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "tag_amcl/map/distance_transform.h"
#include "tag_amcl/map/map_loader.h"
#include "testing/shared_data.h"

namespace tag_amcl {
namespace {

// Differing cells between ours and OpenCV's for `source` (non-zero = distance 0).
size_t DifferingFromOpenCv(const std::vector<uint8_t>& source, int width, int height) {
  cv::Mat zero_at_sources(height, width, CV_8U);
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) zero_at_sources.at<uint8_t>(j, i) = source[j * width + i] ? 0 : 255;
  }
  cv::Mat expected;
  cv::distanceTransform(zero_at_sources, expected, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const std::vector<float> ours = EuclideanDistanceTransform(source, width, height);
  size_t differing = 0;
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) differing += ours[j * width + i] != expected.at<float>(j, i);
  }
  return differing;
}

TEST(EuclideanDistanceTransform, ExactOnASmallCase) {
  // One source in a 5 x 3 grid: distances are sqrt of integer squares.
  std::vector<uint8_t> source(15, 0);
  source[1 * 5 + 1] = 1;
  const std::vector<float> d = EuclideanDistanceTransform(source, 5, 3);
  EXPECT_FLOAT_EQ(d[1 * 5 + 1], 0.0f);
  EXPECT_FLOAT_EQ(d[0 * 5 + 0], std::sqrt(2.0f));
  EXPECT_FLOAT_EQ(d[2 * 5 + 4], std::sqrt(10.0f));
}

TEST(EuclideanDistanceTransform, NoSourceIsInfinitelyFar) {
  const std::vector<float> d = EuclideanDistanceTransform(std::vector<uint8_t>(12, 0), 4, 3);
  for (float v : d) EXPECT_TRUE(std::isinf(v));
}

TEST(EuclideanDistanceTransform, SameAsOpenCvOnRandomGrids) {
  std::mt19937 rng(7);
  for (const double density : {0.001, 0.01, 0.1, 0.5}) {
    for (const auto& [w, h] : {std::pair<int, int>{1, 1}, {1, 57}, {63, 1}, {97, 61}, {200, 150}}) {
      std::bernoulli_distribution occupied(density);
      std::vector<uint8_t> source(static_cast<size_t>(w) * h);
      for (auto& s : source) s = occupied(rng);
      source[rng() % source.size()] = 1;  // at least one source
      EXPECT_EQ(DifferingFromOpenCv(source, w, h), 0u) << w << "x" << h << " density " << density;
    }
  }
}

TEST(EuclideanDistanceTransform, SameAsOpenCvOnRealMaps) {
  for (const char* relative : {"benchmark2d/intel/map.yaml", "benchmark2d/aces/map.yaml", "maps/willow-full-0.05.yaml"}) {
    const std::string yaml = testing::SharedDataFile(relative);
    TAG_AMCL_SKIP_IF_MISSING(yaml);
    const OccupancyMap map = LoadMapFromYaml(yaml);
    std::vector<uint8_t> occupied(static_cast<size_t>(map.width()) * map.height());
    for (int j = 0; j < map.height(); ++j) {
      for (int i = 0; i < map.width(); ++i) occupied[static_cast<size_t>(j) * map.width() + i] = map.isOccupied(i, j);
    }
    EXPECT_EQ(DifferingFromOpenCv(occupied, map.width(), map.height()), 0u) << relative;
  }
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
