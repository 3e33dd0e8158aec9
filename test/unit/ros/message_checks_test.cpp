// Tests include/tag_amcl/ros/message_checks.h: the malformed messages of
// issue 14 (scans, images, stamps) are refused with a reason naming the
// field; real sensors' messages pass.
#include "tag_amcl/ros/image_checks.h"
#include "tag_amcl/ros/message_checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace tag_amcl {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// An S300 scan: 541 beams over 270 degrees.
sensor_msgs::LaserScan S300() {
  sensor_msgs::LaserScan s;
  s.angle_min = static_cast<float>(-0.75 * M_PI);
  s.angle_increment = static_cast<float>(1.5 * M_PI / 540);
  s.angle_max = static_cast<float>(s.angle_min + 540 * s.angle_increment);
  s.range_min = 0.1f;
  s.range_max = 30.0f;
  s.ranges.assign(541, 2.0f);
  return s;
}

TEST(LaserScanProblem, RealScansPass) {
  EXPECT_EQ(LaserScanProblem(S300()), "");
  // The ACES log: 180 beams, angle_increment = pi / 179, angle_max = angle_min + pi.
  sensor_msgs::LaserScan aces = S300();
  aces.angle_min = static_cast<float>(-M_PI / 2);
  aces.angle_max = static_cast<float>(M_PI / 2);
  aces.angle_increment = 0.017550798f;
  aces.ranges.assign(180, 50.0f);
  EXPECT_EQ(LaserScanProblem(aces), "");
  // Drivers that count angle_max one beam past the last range.
  sensor_msgs::LaserScan one_more = S300();
  one_more.angle_max += one_more.angle_increment;
  EXPECT_EQ(LaserScanProblem(one_more), "");
  // A laser sweeping clockwise: negative increment from angle_min > angle_max.
  sensor_msgs::LaserScan clockwise = S300();
  std::swap(clockwise.angle_min, clockwise.angle_max);
  clockwise.angle_increment = -clockwise.angle_increment;
  EXPECT_EQ(LaserScanProblem(clockwise), "");
  // No ranges at all: geometry is fine, the node warns "no usable range".
  sensor_msgs::LaserScan empty = S300();
  empty.ranges.clear();
  EXPECT_EQ(LaserScanProblem(empty), "");
}

TEST(LaserScanProblem, MalformedScansAreRefusedNamingTheField) {
  struct Case {
    const char* name;
    void (*edit)(sensor_msgs::LaserScan*);
    const char* expect;
  };
  const Case cases[] = {
      {"fewer ranges than the angles say", [](sensor_msgs::LaserScan* s) { s->ranges.resize(300); },
       "ranges and angles disagree"},
      {"more ranges than the angles say", [](sensor_msgs::LaserScan* s) { s->ranges.resize(600, 1.0f); },
       "ranges and angles disagree"},
      {"angle_increment 0", [](sensor_msgs::LaserScan* s) { s->angle_increment = 0.0f; }, "angle_increment is 0"},
      {"angle_increment negative", [](sensor_msgs::LaserScan* s) { s->angle_increment = -s->angle_increment; },
       "wrong sign"},
      {"angle_increment NaN", [](sensor_msgs::LaserScan* s) { s->angle_increment = kNaN; }, "must be finite"},
      {"angle_increment inf", [](sensor_msgs::LaserScan* s) { s->angle_increment = kInf; }, "must be finite"},
      {"angle_min > angle_max", [](sensor_msgs::LaserScan* s) { std::swap(s->angle_min, s->angle_max); },
       "wrong sign"},
      {"angle_min NaN", [](sensor_msgs::LaserScan* s) { s->angle_min = kNaN; }, "must be finite"},
      {"angle_max inf", [](sensor_msgs::LaserScan* s) { s->angle_max = kInf; }, "must be finite"},
      {"range_max NaN", [](sensor_msgs::LaserScan* s) { s->range_max = kNaN; }, "range_max"},
      {"range_min NaN", [](sensor_msgs::LaserScan* s) { s->range_min = kNaN; }, "range_min"},
      {"range_min > range_max", [](sensor_msgs::LaserScan* s) { s->range_min = 40.0f; }, "range_min < range_max"},
      {"range_max negative", [](sensor_msgs::LaserScan* s) {
         s->range_min = -5.0f;
         s->range_max = -1.0f;
       }, "range_max > 0"},
      {"100 000 ranges", [](sensor_msgs::LaserScan* s) {
         s->ranges.assign(100000, 1.0f);
         s->angle_increment = static_cast<float>((s->angle_max - s->angle_min) / 99999.0);
       }, "100000 ranges (at most 16384)"},
  };
  for (const Case& c : cases) {
    sensor_msgs::LaserScan scan = S300();
    c.edit(&scan);
    const std::string problem = LaserScanProblem(scan);
    EXPECT_NE(problem.find(c.expect), std::string::npos) << c.name << ": got '" << problem << "'";
  }
}

TEST(LaserScanProblem, UnusableRangesAndIntensities) {
  sensor_msgs::LaserScan scan = S300();
  EXPECT_TRUE(HasUsableRange(scan));
  scan.ranges.assign(541, -1.0f);
  EXPECT_EQ(LaserScanProblem(scan), "");  // well-formed, only empty of readings
  EXPECT_FALSE(HasUsableRange(scan));
  scan.ranges.assign(541, kNaN);
  EXPECT_FALSE(HasUsableRange(scan));
  scan.ranges[200] = 29.9f;
  EXPECT_TRUE(HasUsableRange(scan));

  EXPECT_EQ(IntensitiesProblem(scan), "");  // none
  scan.intensities.assign(541, 100.0f);
  EXPECT_EQ(IntensitiesProblem(scan), "");  // one per range
  scan.intensities.assign(1000, 100.0f);
  EXPECT_EQ(IntensitiesProblem(scan), "1000 intensities for 541 ranges (ignored)");
}

TEST(StampProblem, FarFutureStampsAndNoClock) {
  const ros::Time now(1000.0);
  EXPECT_EQ(StampProblem(ros::Time(1000.5), now, 1.0), "");
  EXPECT_EQ(StampProblem(ros::Time(10.0), now, 1.0), "");  // old: the scan queue's business
  // The stamp of issue 14 that killed the node: 4e9 s is beyond ros::Duration's range from now.
  const ros::Time far(4000000000u, 0u);
  EXPECT_THROW((void)(far - now), std::runtime_error);
  const std::string problem = StampProblem(far, now, 1.0);
  EXPECT_NE(problem.find("ahead of the clock"), std::string::npos) << problem;
  EXPECT_NEAR(SecondsAfter(far, now), 4e9 - 1000.0, 1e-3);
  EXPECT_NE(StampProblem(ros::Time(5.0), ros::Time(), 1.0).find("no clock yet"), std::string::npos);
}

sensor_msgs::Image Mono(unsigned width, unsigned height) {
  sensor_msgs::Image m;
  m.encoding = "mono8";
  m.width = width;
  m.height = height;
  m.step = width;
  m.data.assign(static_cast<size_t>(width) * height, 128);
  return m;
}

TEST(ImageProblem, HeadersMustDescribeTheData) {
  EXPECT_EQ(ImageProblem(Mono(640, 480)), "");
  sensor_msgs::Image bgr = Mono(640, 480);
  bgr.encoding = "bgr8";
  bgr.step = 640 * 3 + 64;  // padded rows are fine
  bgr.data.assign(static_cast<size_t>(bgr.step) * 480, 0);
  EXPECT_EQ(ImageProblem(bgr), "");

  sensor_msgs::Image long_data = Mono(640, 480);
  long_data.data.resize(3 * 640 * 480);
  EXPECT_NE(ImageProblem(long_data).find("bytes of data, but step x height"), std::string::npos);
  sensor_msgs::Image short_data = Mono(640, 480);
  short_data.data.resize(1000);
  EXPECT_NE(ImageProblem(short_data).find("1000 bytes"), std::string::npos);
  sensor_msgs::Image unknown = Mono(64, 64);
  unknown.encoding = "foo99";
  EXPECT_EQ(ImageProblem(unknown), "unknown encoding 'foo99'");
  sensor_msgs::Image narrow_step = Mono(64, 64);
  narrow_step.encoding = "rgb8";
  EXPECT_NE(ImageProblem(narrow_step).find("less than a row"), std::string::npos);
  sensor_msgs::Image huge = Mono(1, 1);
  huge.width = 100000;
  huge.height = 100000;
  EXPECT_NE(ImageProblem(huge).find("each side 1 to 16384"), std::string::npos);
  EXPECT_NE(ImageProblem(Mono(0, 480)).find("0x480"), std::string::npos);
}

TEST(CompressedImageProblem, JpegAndPngOnly) {
  sensor_msgs::CompressedImage jpeg;
  jpeg.format = "jpeg";
  cv::imencode(".jpg", cv::Mat(48, 64, CV_8UC1, cv::Scalar(90)), jpeg.data);
  EXPECT_EQ(CompressedImageProblem(jpeg), "");
  sensor_msgs::CompressedImage png;
  png.format = "png";
  cv::imencode(".png", cv::Mat(48, 64, CV_8UC1, cv::Scalar(90)), png.data);
  EXPECT_EQ(CompressedImageProblem(png), "");

  sensor_msgs::CompressedImage empty;
  empty.format = "jpeg";
  EXPECT_EQ(CompressedImageProblem(empty), "no data (format 'jpeg')");
  sensor_msgs::CompressedImage truncated = jpeg;
  truncated.data.resize(20);  // the header only
  EXPECT_NE(CompressedImageProblem(truncated).find("truncated"), std::string::npos);
  sensor_msgs::CompressedImage other;
  other.format = "foo";
  other.data = {'G', 'I', 'F', '8', '9', 'a', 0, 0, 0, 0};
  EXPECT_NE(CompressedImageProblem(other).find("neither JPEG nor PNG (format 'foo')"), std::string::npos);
}

TEST(CompressedImageSize, ReadFromTheHeaderOfJpegAndPng) {
  for (const char* ext : {".jpg", ".png"}) {
    sensor_msgs::CompressedImage m;
    cv::imencode(ext, cv::Mat(48, 64, CV_8UC3, cv::Scalar(90, 20, 200)), m.data);
    unsigned w = 0, h = 0;
    ASSERT_TRUE(CompressedImageSize(m, &w, &h)) << ext;
    EXPECT_EQ(w, 64u) << ext;
    EXPECT_EQ(h, 48u) << ext;
    EXPECT_EQ(CompressedImageSizeProblem(m, 64, 48), "") << ext;
    EXPECT_EQ(CompressedImageSizeProblem(m, 640, 480), "image is 64x48 but camera_info says 640x480 (not decoded)");
  }
  sensor_msgs::CompressedImage junk;
  junk.data = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x01, 0xFF, 0xD9};  // a segment length < 2
  unsigned w = 0, h = 0;
  EXPECT_FALSE(CompressedImageSize(junk, &w, &h));
  EXPECT_EQ(CompressedImageSizeProblem(junk, 640, 480), "");  // left to the decoder
}

// Found by fuzzing: an 18 KB JPEG (a 320x240 frame) whose frame header says
// 16000x16000 passed CompressedImageProblem; tag_localizer_node decoded it
// (256 MB, 4 s under ASan) before its size was compared with camera_info.
// Its size is now read from the header and compared first.
TEST(CompressedImageSize, AJpegDeclaringGigapixelsIsRefusedBeforeDecoding) {
  sensor_msgs::CompressedImage m;
  m.format = "jpeg";
  cv::imencode(".jpg", cv::Mat(240, 320, CV_8UC1, cv::Scalar(90)), m.data);
  size_t sof = 2;
  while (!(m.data[sof] == 0xFF && m.data[sof + 1] == 0xC0)) ++sof;
  m.data[sof + 5] = m.data[sof + 7] = 16000 >> 8;
  m.data[sof + 6] = m.data[sof + 8] = 16000 & 0xFF;
  EXPECT_EQ(CompressedImageProblem(m), "");
  EXPECT_EQ(CompressedImageSizeProblem(m, 640, 360), "image is 16000x16000 but camera_info says 640x360 (not decoded)");
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
