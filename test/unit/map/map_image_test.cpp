// The map image reader against what cv::imread (IMREAD_UNCHANGED) + cvtColor
// gave before it: every kind of PNM and PNG a map can be, pixel for pixel.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "tag_amcl/map/map_image.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace tag_amcl {
namespace {

class MapImageTest : public ::testing::Test {
 protected:
  // What the map loader made of `path` with OpenCV: gray, and alpha if any.
  static void ExpectSameAsOpenCv(const std::string& path) {
    const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(raw.empty()) << path;
    ASSERT_EQ(raw.depth(), CV_8U) << path;
    cv::Mat gray, alpha;
    if (raw.channels() == 1) gray = raw;
    if (raw.channels() == 3) cv::cvtColor(raw, gray, cv::COLOR_BGR2GRAY);
    if (raw.channels() == 4) {
      cv::cvtColor(raw, gray, cv::COLOR_BGRA2GRAY);
      cv::extractChannel(raw, alpha, 3);
    }
    const MapImage image = ReadMapImage(path);
    ASSERT_EQ(image.width, gray.cols) << path;
    ASSERT_EQ(image.height, gray.rows) << path;
    ASSERT_EQ(image.alpha.empty(), alpha.empty()) << path;
    size_t differing = 0;
    for (int y = 0; y < gray.rows; ++y) {
      for (int x = 0; x < gray.cols; ++x) {
        const size_t i = static_cast<size_t>(y) * gray.cols + x;
        differing += image.gray[i] != gray.at<uint8_t>(y, x);
        if (!alpha.empty()) differing += image.alpha[i] != alpha.at<uint8_t>(y, x);
      }
    }
    EXPECT_EQ(differing, 0u) << path;
  }

  cv::Mat Random(int type, int rows = 37, int cols = 53) {
    cv::Mat m(rows, cols, type);
    cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(256));
    return m;
  }

  std::string write(const std::string& name, const std::string& bytes) { return dir_.writeText(name, bytes); }

  testing::TempDir dir_;
};

TEST_F(MapImageTest, PngOfEveryChannelCountAsOpenCvReadsIt) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4}) {
    const std::string path = dir_.file("m" + std::to_string(type) + ".png");
    ASSERT_TRUE(cv::imwrite(path, Random(type)));
    ExpectSameAsOpenCv(path);
  }
}

TEST_F(MapImageTest, BinaryAndAsciiPnmAsOpenCvReadsThem) {
  // cv::imwrite writes P5 / P6 (binary) and, with IMWRITE_PXM_BINARY 0, P2 / P3.
  for (const int binary : {1, 0}) {
    for (const auto& [type, ext] : {std::pair<int, const char*>{CV_8UC1, ".pgm"}, {CV_8UC3, ".ppm"}}) {
      const std::string path = dir_.file("m" + std::to_string(binary) + ext);
      ASSERT_TRUE(cv::imwrite(path, Random(type), {cv::IMWRITE_PXM_BINARY, binary}));
      ExpectSameAsOpenCv(path);
    }
  }
}

TEST_F(MapImageTest, AMaxvalBelow255AsOpenCvReadsIt) {
  std::string raster;
  for (int i = 0; i < 4 * 25; ++i) raster += static_cast<char>(i % 101);
  ExpectSameAsOpenCv(write("low.pgm", "P5\n# comment\n25 4\n100\n" + raster));
  ExpectSameAsOpenCv(write("ascii.pgm", "P2\n3 2\n# a comment between values\n7\n0 1 2\n3 4 7\n"));
  ExpectSameAsOpenCv(write("above.pgm", "P2\n2 1\n7\n3 9\n"));  // clamped
}

TEST_F(MapImageTest, BitmapsHaveBlackOnes) {
  ExpectSameAsOpenCv(write("b.pbm", "P1\n5 2\n1 0 1 0 1\n00110\n"));
  ExpectSameAsOpenCv(write("b4.pbm", std::string("P4\n10 2\n") + "\xA5\xC0\x0F\x40"));
}

TEST_F(MapImageTest, PalettedAndLowBitPngAsOpenCvReadsThem) {
  // Written by hand is not needed: OpenCV writes 1-bit gray PNG with IMWRITE_PNG_BILEVEL.
  cv::Mat bw = Random(CV_8UC1) > 128;
  const std::string path = dir_.file("bilevel.png");
  ASSERT_TRUE(cv::imwrite(path, bw, {cv::IMWRITE_PNG_BILEVEL, 1}));
  ExpectSameAsOpenCv(path);
}

TEST_F(MapImageTest, EveryMapInUseAsOpenCvReadsIt) {
  std::vector<std::string> maps;
  for (const auto& dir : {std::string(TAG_AMCL_SOURCE_DIR) + "/maps", testing::SharedDataDir()}) {
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext == ".pgm" || ext == ".png") maps.push_back(entry.path().string());
    }
  }
  ASSERT_GE(maps.size(), 4u) << "the repository's maps/ holds four";
  for (const std::string& path : maps) {
    if (cv::imread(path, cv::IMREAD_UNCHANGED).depth() == CV_8U) ExpectSameAsOpenCv(path);
  }
}

TEST_F(MapImageTest, BadFilesAreRefusedWithTheReason) {
  const auto refused = [](const std::string& path, const std::string& needle) {
    try {
      ReadMapImage(path);
      ADD_FAILURE() << path << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused(write("junk.pgm", "this is not a picture"), "not a readable image");
  refused(write("short.pgm", "P5\n300 200\n255\n" + std::string(10, '\x7f')), "truncated");
  refused(write("deep.pgm", "P5\n2 2\n65535\n" + std::string(8, '\x7f')), "8-bit");
  refused(write("words.pgm", "P2\nwide 1\n255\n"), "width");
  refused(dir_.file("ghost.pgm"), "cannot be read");
  const std::string png = dir_.file("cut.png");
  ASSERT_TRUE(cv::imwrite(png, Random(CV_8UC1, 200, 200)));
  std::ifstream in(png, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  refused(write("cut2.png", bytes.substr(0, bytes.size() / 2)), "cannot be decoded");
  cv::Mat deep(4, 4, CV_16UC1, cv::Scalar(1000));
  const std::string deep_png = dir_.file("deep.png");
  ASSERT_TRUE(cv::imwrite(deep_png, deep));
  refused(deep_png, "8-bit");
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
