// ~saved_pose read back by a restarted node, and whether ~initial_pose_* are
// still the save's (also when the node was killed while writing them).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tag_amcl/ros/pose_saver.h"

namespace tag_amcl {
namespace {

XmlRpc::XmlRpcValue Record() {
  XmlRpc::XmlRpcValue v;
  v["x"] = 1.0;
  v["y"] = 2.0;
  v["a"] = 0.5;
  v["cov_xx"] = 0.04;
  v["cov_yy"] = 0.09;
  v["cov_aa"] = 0.01;
  v["odom_x"] = 3.0;
  v["odom_y"] = 4.0;
  v["odom_a"] = -0.5;
  v["stamp"] = 100.5;
  return v;
}

TEST(SavedPoseRecord, ReadsEveryMember) {
  XmlRpc::XmlRpcValue v = Record();
  v["stamp"] = 100;  // a whole number comes back from the master as int
  const auto r = ReadSavedPose(v);
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->saved.pose.y, 2.0);
  EXPECT_DOUBLE_EQ(r->saved.odom.yaw, -0.5);
  EXPECT_DOUBLE_EQ(r->saved.stamp, 100.0);
  EXPECT_DOUBLE_EQ(r->saved.covariance(1, 1), 0.09);
  EXPECT_DOUBLE_EQ(r->saved.covariance(0, 1), 0.0);
  EXPECT_FALSE(r->before);
}

TEST(SavedPoseRecord, NothingWhenAMemberIsMissingOrBad) {
  EXPECT_FALSE(ReadSavedPose(XmlRpc::XmlRpcValue(1.0)));
  for (const char* name : {"x", "a", "cov_aa", "odom_y", "stamp"}) {
    XmlRpc::XmlRpcValue v = Record();
    v[name] = std::string("1.0");
    EXPECT_FALSE(ReadSavedPose(v)) << name << " as a string";
    v[name] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(ReadSavedPose(v)) << name << " NaN";
  }
  XmlRpc::XmlRpcValue negative = Record();
  negative["cov_yy"] = -0.1;
  EXPECT_FALSE(ReadSavedPose(negative));
  XmlRpc::XmlRpcValue partial;
  partial["x"] = 1.0;
  EXPECT_FALSE(ReadSavedPose(partial));
}

TEST(SavedPoseRecord, InitialPoseIsTheSavesOrSomeStillTheOneBefore) {
  XmlRpc::XmlRpcValue v = Record();
  v["before_x"] = 0.9;
  v["before_y"] = 1.8;
  v["before_a"] = 0.4;
  const auto r = ReadSavedPose(v);
  ASSERT_TRUE(r && r->before);
  EXPECT_TRUE(InitialPoseIsSaved(*r, Pose2(1.0, 2.0, 0.5)));
  // Killed after initial_pose_x was written, before _y and _a.
  EXPECT_TRUE(InitialPoseIsSaved(*r, Pose2(1.0, 1.8, 0.4)));
  // Killed after the record, before any amcl key.
  EXPECT_TRUE(InitialPoseIsSaved(*r, Pose2(0.9, 1.8, 0.4)));
  // A launch file (or anyone) set a pose since.
  EXPECT_FALSE(InitialPoseIsSaved(*r, Pose2(5.0, 2.0, 0.5)));
  EXPECT_FALSE(InitialPoseIsSaved(*r, Pose2(1.0, 2.0, 0.0)));
  // Without a pose before (the node's first save, started without one), only the save's.
  const auto first = ReadSavedPose(Record());
  ASSERT_TRUE(first);
  EXPECT_TRUE(InitialPoseIsSaved(*first, Pose2(1.0, 2.0, 0.5)));
  EXPECT_FALSE(InitialPoseIsSaved(*first, Pose2(0.9, 2.0, 0.5)));
}

TEST(SavedPoseRecord, AnIncompletePoseBeforeIsNone) {
  XmlRpc::XmlRpcValue v = Record();
  v["before_x"] = 0.9;
  const auto r = ReadSavedPose(v);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->before);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
