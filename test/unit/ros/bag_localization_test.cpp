// BagStructureProblem / RunLocalizerOnBag on bags whose length fields lie:
// rosbag allocates what a record claims before reading it, so each of these
// used to cost gigabytes (fuzz_bag's out-of-memory,
// test/fuzz/corpus/fuzz_bag/oom-8782e0d9); now each is refused at once with
// the byte where the bag breaks.
#include "tag_amcl/ros/bag_localization.h"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <fstream>
#include <iterator>
#include <string>

#include "testing/ascii_map.h"
#include "testing/temp_dir.h"

namespace tag_amcl {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void Spit(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// A bag of three scans, as rosbag writes it.
std::string WriteBag(const std::string& path, rosbag::compression::CompressionType compression) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(compression);
  for (int k = 0; k < 3; ++k) {
    sensor_msgs::LaserScan scan;
    scan.header.stamp = ros::Time(100 + k);
    scan.header.frame_id = "laser";
    scan.angle_min = -1.0f;
    scan.angle_max = 1.0f;
    scan.angle_increment = 0.5f;
    scan.range_min = 0.1f;
    scan.range_max = 10.0f;
    scan.ranges.assign(5, 2.0f);
    bag.write("/scan", scan.header.stamp, scan);
  }
  bag.close();
  return path;
}

// Overwrites the 4 bytes at `at` with a little-endian value.
void Poke(std::string* bytes, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k) (*bytes)[at + k] = static_cast<char>((v >> (8 * k)) & 0xff);
}

TEST(BagStructureTest, BagsAsRosbagWritesThemPass) {
  testing::TempDir dir;
  EXPECT_EQ(BagStructureProblem(WriteBag(dir.file("none.bag"), rosbag::compression::Uncompressed)), "");
  EXPECT_EQ(BagStructureProblem(WriteBag(dir.file("lz4.bag"), rosbag::compression::LZ4)), "");
  EXPECT_EQ(BagStructureProblem(WriteBag(dir.file("bz2.bag"), rosbag::compression::BZ2)), "");
}

TEST(BagStructureTest, AHeaderLengthBeyondTheFileIsRefused) {
  testing::TempDir dir;
  std::string bytes = Slurp(WriteBag(dir.file("a.bag"), rosbag::compression::Uncompressed));
  Poke(&bytes, 13, 0x8a000000u);  // the bag header record's header length
  Spit(dir.file("b.bag"), bytes);
  const std::string problem = BagStructureProblem(dir.file("b.bag"));
  EXPECT_NE(problem.find("record at byte 13 claims a 2315255808-byte header"), std::string::npos) << problem;
}

TEST(BagStructureTest, ATruncatedBagIsRefused) {
  testing::TempDir dir;
  const std::string bytes = Slurp(WriteBag(dir.file("a.bag"), rosbag::compression::Uncompressed));
  Spit(dir.file("cut.bag"), bytes.substr(0, bytes.size() - 30));
  EXPECT_NE(BagStructureProblem(dir.file("cut.bag")), "");
}

TEST(BagStructureTest, ACompressedChunkClaimingGigabytesIsRefused) {
  testing::TempDir dir;
  std::string bytes = Slurp(WriteBag(dir.file("a.bag"), rosbag::compression::LZ4));
  const size_t size_field = bytes.find(std::string("size=", 5), 13);
  ASSERT_NE(size_field, std::string::npos);
  Poke(&bytes, size_field + 5, 0xf0000000u);
  Spit(dir.file("b.bag"), bytes);
  const std::string problem = BagStructureProblem(dir.file("b.bag"));
  EXPECT_NE(problem.find("bytes uncompressed, more than"), std::string::npos) << problem;
}

TEST(BagStructureTest, NotABagIsLeftToRosbag) {
  testing::TempDir dir;
  Spit(dir.file("x.bag"), "hello");
  EXPECT_EQ(BagStructureProblem(dir.file("x.bag")), "");
}

// The message with which RunLocalizerOnBag (default parameters, a box map)
// refused the bag at `path`; "" when it ran through.
std::string RunOn(const std::string& path) {
  LocalizerNodeParams params;
  auto map = std::make_shared<const OccupancyMap>(testing::BoxMap(20, 20, 0.1));
  Localizer localizer(params.localizer, map);
  BagRunOptions options;
  options.bag_path = path;
  try {
    RunLocalizerOnBag(options, params, &localizer, [](const ScanRecord&) {});
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The input fuzz_bag found: a corrupted connection record's header length;
// rosbag asked for 2.3 GB. Refused naming the bag, nothing allocated.
TEST(BagStructureTest, TheFuzzersOutOfMemoryBagIsRefused) {
  const std::string path = std::string(TAG_AMCL_SOURCE_DIR) + "/test/fuzz/corpus/fuzz_bag/oom-8782e0d9";
  EXPECT_NE(BagStructureProblem(path), "");
  const std::string refusal = RunOn(path);
  EXPECT_NE(refusal, "") << "no exception";
  EXPECT_NE(refusal.find("oom-8782e0d9 cannot be read: record at byte"), std::string::npos) << refusal;
}

// The next one fuzz_bag found (test/fuzz/corpus/fuzz_bag/oom-2f0d4917): the
// records fit, but a tf message's list of transforms claims more entries than
// the message holds; ROS's deserializer resized the list first (583 GB).
// Now the lists of every /tf and scan message are checked before it is read.
TEST(BagMessagesTest, ATfListLongerThanItsMessageIsRefused) {
  testing::TempDir dir;
  {
    rosbag::Bag bag(dir.file("a.bag"), rosbag::bagmode::Write);
    tf2_msgs::TFMessage tf;
    tf.transforms.resize(1);
    tf.transforms[0].header.stamp = ros::Time(100);
    tf.transforms[0].header.frame_id = "odom";
    tf.transforms[0].child_frame_id = "base_link_marker";
    tf.transforms[0].transform.rotation.w = 1.0;
    bag.write("/tf", ros::Time(100), tf);
    bag.close();
  }
  std::string bytes = Slurp(dir.file("a.bag"));
  const size_t child = bytes.rfind("base_link_marker");
  ASSERT_NE(child, std::string::npos);
  // count, seq, stamp (8), "odom" with its length, the child's length
  Poke(&bytes, child - 4 - 8 - 8 - 4 - 4, 0x7fffffffu);
  Spit(dir.file("b.bag"), bytes);
  EXPECT_EQ(BagStructureProblem(dir.file("b.bag")), "");  // the records themselves fit
  EXPECT_NE(RunOn(dir.file("b.bag")).find("tf2_msgs/TFMessage on /tf at 100.000000 s is corrupted (a list longer than "
                                          "the message)"),
            std::string::npos)
      << RunOn(dir.file("b.bag"));
}

TEST(BagMessagesTest, TheFuzzersSecondOutOfMemoryBagIsRefused) {
  const std::string what = RunOn(std::string(TAG_AMCL_SOURCE_DIR) + "/test/fuzz/corpus/fuzz_bag/oom-2f0d4917");
  EXPECT_NE(what.find("cannot be read"), std::string::npos) << what;
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
