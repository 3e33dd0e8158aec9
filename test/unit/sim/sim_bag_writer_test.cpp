// tag_amcl_sim_bag's writer: the same scenario and seed give a byte-identical
// bag, another seed gives other noise on the same truth, and the bag holds
// what a Robotino recording holds (no map frame).

#include "tag_amcl/ros/sim_bag_writer.h"

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>

#include "tag_amcl/sim/scenario_loader.h"
#include "testing/temp_dir.h"

namespace tag_amcl {
namespace {

const std::string kScenarios = std::string(TAG_AMCL_SOURCE_DIR) + "/scenarios";

Scenario ShortFactory(uint64_t seed) {
  Scenario s = LoadScenario(kScenarios + "/factory.yaml");
  s.seed = seed;
  s.duration = 2.0;
  s.camera.rate = 5.0;  // keeps the bags small; the clocks are what matter
  return s;
}

std::string WriteBag(const Scenario& scenario, const std::string& path) {
  Simulator sim(scenario);
  SimBagWriter writer(path, sim, SimBagOptions{});
  sim.runUntil(sim.endTime(), &writer);
  writer.close();
  return path;
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

template <typename M>
std::vector<typename M::ConstPtr> Read(const std::string& path, const std::string& topic) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<typename M::ConstPtr> out;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(topic))) {
    out.push_back(m.instantiate<M>());
  }
  return out;
}

TEST(SimBagWriterTest, SameSeedByteIdenticalOtherSeedOtherNoise) {
  testing::TempDir dir;
  const std::string a = WriteBag(ShortFactory(5), dir.file("a.bag"));
  const std::string b = WriteBag(ShortFactory(5), dir.file("b.bag"));
  const std::string c = WriteBag(ShortFactory(6), dir.file("c.bag"));
  const std::string bytes_a = Bytes(a);
  ASSERT_GT(bytes_a.size(), 1000000u);
  EXPECT_TRUE(bytes_a == Bytes(b)) << "same seed, different bags";
  EXPECT_FALSE(bytes_a == Bytes(c));

  // Another seed: the same messages and the same truth, other noise.
  const auto scans_a = Read<sensor_msgs::LaserScan>(a, "/scan");
  const auto scans_c = Read<sensor_msgs::LaserScan>(c, "/scan");
  ASSERT_EQ(scans_a.size(), scans_c.size());
  int differing = 0;
  for (size_t k = 0; k < scans_a.size(); ++k) {
    EXPECT_EQ(scans_a[k]->header.stamp, scans_c[k]->header.stamp);
    differing += scans_a[k]->ranges != scans_c[k]->ranges;
  }
  EXPECT_EQ(differing, static_cast<int>(scans_a.size()));
  const auto truth_a = Read<nav_msgs::Odometry>(a, "/ground_truth");
  const auto truth_c = Read<nav_msgs::Odometry>(c, "/ground_truth");
  ASSERT_EQ(truth_a.size(), truth_c.size());
  for (size_t k = 0; k < truth_a.size(); ++k) EXPECT_EQ(truth_a[k]->pose.pose, truth_c[k]->pose.pose);
  const auto odom_a = Read<nav_msgs::Odometry>(a, "/odom");
  const auto odom_c = Read<nav_msgs::Odometry>(c, "/odom");
  EXPECT_NE(odom_a.back()->pose.pose, odom_c.back()->pose.pose);
  const auto image_a = Read<sensor_msgs::Image>(a, "/camera/image_raw");
  const auto image_c = Read<sensor_msgs::Image>(c, "/camera/image_raw");
  ASSERT_EQ(image_a.size(), image_c.size());
  for (size_t k = 0; k < image_a.size(); ++k) EXPECT_NE(image_a[k]->data, image_c[k]->data);
}

TEST(SimBagWriterTest, HoldsARobotinoRecording) {
  testing::TempDir dir;
  const std::string path = WriteBag(ShortFactory(1), dir.file("run.bag"));
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::map<std::string, int> counts;
  std::map<std::string, std::string> types;
  bool tf_static_latched = false;
  std::set<std::pair<std::string, std::string>> tf_edges;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    ++counts[m.getTopic()];
    types[m.getTopic()] = m.getDataType();
    if (m.getTopic() == "/tf_static") {
      const auto header = m.getConnectionHeader();
      tf_static_latched = header && header->count("latching") && header->at("latching") == "1";
    }
    if (m.getTopic() == "/tf" || m.getTopic() == "/tf_static") {
      const tf2_msgs::TFMessage::ConstPtr tf = m.instantiate<tf2_msgs::TFMessage>();
      for (const auto& t : tf->transforms) tf_edges.insert({t.header.frame_id, t.child_frame_id});
    }
  }
  EXPECT_EQ(types["/scan"], "sensor_msgs/LaserScan");
  EXPECT_EQ(types["/odom"], "nav_msgs/Odometry");
  EXPECT_EQ(types["/camera/image_raw"], "sensor_msgs/Image");
  EXPECT_EQ(types["/camera/camera_info"], "sensor_msgs/CameraInfo");
  EXPECT_EQ(types["/omnicam/image_raw"], "sensor_msgs/Image");
  EXPECT_EQ(types["/ground_truth"], "nav_msgs/Odometry");
  EXPECT_EQ(counts["/scan"], 26);    // 12.5 Hz over [0, 2] s
  EXPECT_EQ(counts["/odom"], 101);   // 50 Hz
  EXPECT_EQ(counts["/tf"], 101);
  EXPECT_EQ(counts["/camera/image_raw"], 10);
  EXPECT_EQ(counts["/camera/camera_info"], 10);
  EXPECT_EQ(counts["/omnicam/image_raw"], 20);
  EXPECT_EQ(counts["/tf_static"], 1);
  EXPECT_TRUE(tf_static_latched);
  const std::set<std::pair<std::string, std::string>> expected = {
      {"odom", "base_link"}, {"base_link", "laser"}, {"base_link", "camera_link"},
      {"camera_link", "camera_optical_frame"}, {"base_link", "omnicam_link"}};
  EXPECT_EQ(tf_edges, expected);  // never map -> odom
  const auto info = Read<sensor_msgs::CameraInfo>(path, "/camera/camera_info").front();
  const auto image = Read<sensor_msgs::Image>(path, "/camera/image_raw").front();
  EXPECT_EQ(info->header.stamp, image->header.stamp);
  EXPECT_EQ(info->header.frame_id, "camera_optical_frame");
  EXPECT_EQ(info->width, 1280u);
  EXPECT_EQ(image->encoding, "mono8");
  EXPECT_EQ(image->step, 1280u);
  EXPECT_EQ(info->distortion_model, "plumb_bob");
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
