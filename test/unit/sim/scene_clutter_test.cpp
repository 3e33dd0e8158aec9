// Tests include/tag_amcl/sim/scene_clutter.h: validation, the walkers (in
// free space, moving at their speeds, some next to the robot's path, the same
// for the same seed), the disc range by hand, the static changes to the grid,
// what the laser sees of it, and the scenario's clutter block.
#include "tag_amcl/sim/scene_clutter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sim_test_worlds.h"
#include "tag_amcl/sim/laser_simulator.h"
#include "tag_amcl/sim/scenario_loader.h"

namespace tag_amcl {
namespace {

bool Mentions(const std::vector<std::string>& problems, const std::string& what) {
  for (const std::string& p : problems)
    if (p.find(what) != std::string::npos) return true;
  return false;
}

RobotPath StraightPath() {
  return RobotPath::FromWaypoints({{0.0, Pose2(1.0, 2.5, 0.0)}, {20.0, Pose2(7.0, 2.5, 0.0)}});
}

// One walker whose goals lie 0.4-0.5 m from a robot standing at `robot`.
SceneClutter OnePersonBeside(const OccupancyMap& map, const Pose2& robot) {
  SceneClutterParams one;
  one.people = 1;
  one.near_robot = 1;
  one.near_distance = 0.5;
  return SceneClutter(one, map, RobotPath::FromWaypoints({{0.0, robot}}), 10.0, 1);
}

TEST(SceneClutterParams, DefaultsAreValidAndMessagesNameTheField) {
  EXPECT_TRUE(ValidateSceneClutterParams(SceneClutterParams()).empty());
  SceneClutterParams p;
  p.people = 2;
  p.near_robot = 3;
  p.radius_min = 0.0;
  p.speed_max = 0.1;  // < speed_min 0.5
  p.objects.push_back({1.0, 0.5, 0.0, 1.0});
  const auto e = ValidateSceneClutterParams(p);
  EXPECT_TRUE(Mentions(e, "clutter.near_robot (3) must be in [0, people]"));
  EXPECT_TRUE(Mentions(e, "clutter.radius must be [min, max]"));
  EXPECT_TRUE(Mentions(e, "clutter.speed must be [min, max]"));
  EXPECT_TRUE(Mentions(e, "clutter.objects[0] must have x: [min, max], y: [min, max] with min < max"));
}

TEST(SceneClutter, RangeToDiscsByHand) {
  const std::vector<ClutterDisc> discs = {{3.0, 0.0, 0.5}, {2.0, 2.0, 0.2}};
  EXPECT_NEAR(SceneClutter::RangeToDiscs(discs, 0.0, 0.0, 1.0, 0.0), 2.5, 1e-12);
  // Off by 0.3 from the centre line: 3 - sqrt(0.25 - 0.09) = 2.6.
  EXPECT_NEAR(SceneClutter::RangeToDiscs(discs, 0.0, 0.3, 1.0, 0.0), 2.6, 1e-12);
  EXPECT_TRUE(std::isinf(SceneClutter::RangeToDiscs(discs, 0.0, 0.0, -1.0, 0.0)));  // behind
  EXPECT_TRUE(std::isinf(SceneClutter::RangeToDiscs(discs, 0.0, 0.6, 1.0, 0.0)));   // passes beside
  const double d = 1.0 / std::sqrt(2.0);
  EXPECT_NEAR(SceneClutter::RangeToDiscs(discs, 0.0, 0.0, d, d), std::hypot(2.0, 2.0) - 0.2, 1e-12);
}

TEST(SceneClutter, WalkersStayInFreeSpaceMoveAtTheirSpeedAndRepeatForASeed) {
  const OccupancyMap map = testing::BoxRoomMap(0.0, 0.0, 8.0, 5.0);
  SceneClutterParams p;
  p.people = 6;
  p.near_robot = 2;
  const SceneClutter a(p, map, StraightPath(), 60.0, 3), b(p, map, StraightPath(), 60.0, 3),
      c(p, map, StraightPath(), 60.0, 4);
  std::vector<ClutterDisc> da, db, dc, before;
  double near_path = 1e9, fastest = 0.0;
  bool any_moved = false;
  for (double t = 0.0; t <= 60.0; t += 0.1) {
    a.discsAt(t, &da);
    b.discsAt(t, &db);
    c.discsAt(t, &dc);
    ASSERT_EQ(da.size(), 6u);
    for (size_t k = 0; k < da.size(); ++k) {
      int i, j;
      map.worldToCell(da[k].x, da[k].y, &i, &j);
      ASSERT_TRUE(map.inBounds(i, j) && map.isFree(i, j)) << "walker " << k << " at t = " << t;
      ASSERT_EQ(da[k].x, db[k].x);
      ASSERT_GE(da[k].radius, p.radius_min);
      ASSERT_LE(da[k].radius, p.radius_max);
      if (k < 2) near_path = std::min(near_path, std::fabs(da[k].y - 2.5));
      if (!before.empty()) {
        const double v = std::hypot(da[k].x - before[k].x, da[k].y - before[k].y) / 0.1;
        fastest = std::max(fastest, v);
        any_moved = any_moved || v > 0.0;
      }
    }
    before = da;
  }
  EXPECT_TRUE(any_moved);
  EXPECT_LE(fastest, p.speed_max + 1e-9);
  EXPECT_LE(near_path, p.near_distance);  // the near walkers come beside the path
  c.discsAt(30.0, &dc);
  a.discsAt(30.0, &da);
  EXPECT_NE(da[0].x, dc[0].x);  // another seed, another crowd
}

TEST(SceneClutter, TheLaserSeesObjectsChangesAndPeopleTheMapDoesNotHold) {
  const OccupancyMap map = testing::BoxRoomMap(0.0, 0.0, 8.0, 5.0);
  const World world(testing::PlainWorldParams(), map);
  LaserSimParams lp;
  lp.laser_in_base = Pose3{0.0, 0.0, 0.2, 0.0, 0.0, 0.0};
  lp.angle_min = 0.0;
  lp.angle_increment = M_PI / 2;
  lp.beams = 2;  // ahead (+x) and left (+y)
  SceneClutterParams p;
  p.objects.push_back({5.0, 5.5, 2.0, 3.0});    // a box ahead of (2, 2.5)
  p.cleared.push_back({1.5, 2.5, 4.9, 5.4});    // the wall to the left opens (a door)
  const SceneClutter clutter(p, map, StraightPath(), 10.0, 1);
  std::vector<float> plain, cluttered;
  LaserSimulator(lp, world).scan(Pose2(2.0, 2.5, 0.0), nullptr, &plain);
  LaserSimulator(lp, world, &clutter).scan(Pose2(2.0, 2.5, 0.0), 0.0, nullptr, &cluttered);
  EXPECT_NEAR(plain[0], 6.0, 0.06);
  EXPECT_NEAR(cluttered[0], 3.0, 0.06);    // the box
  EXPECT_NEAR(plain[1], 2.5, 0.06);
  EXPECT_GT(cluttered[1], plain[1] + 0.4);  // through the open door
  // A person standing in front of the laser.
  const SceneClutter person = OnePersonBeside(map, Pose2(2.0, 2.5, 0.0));
  std::vector<ClutterDisc> discs;
  person.discsAt(0.0, &discs);
  ASSERT_EQ(discs.size(), 1u);
  LaserSimParams all = lp;
  all.angle_min = -M_PI;
  all.angle_increment = M_PI / 180;
  all.beams = 360;
  std::vector<float> with_person, without;
  LaserSimulator(all, world, &person).scan(Pose2(2.0, 2.5, 0.0), 0.0, nullptr, &with_person);
  LaserSimulator(all, world).scan(Pose2(2.0, 2.5, 0.0), nullptr, &without);
  int shorter = 0;
  for (size_t k = 0; k < with_person.size(); ++k) {
    ASSERT_LE(with_person[k], without[k] + 1e-6f);
    if (with_person[k] < without[k] - 0.05f) ++shorter;
  }
  EXPECT_GT(shorter, 10);  // a disc 0.4-0.5 m away covers tens of degrees
}

TEST(SceneClutter, APersonBetweenTheCameraAndATagBlocksIt) {
  const OccupancyMap map = testing::BoxRoomMap(0.0, 0.0, 8.0, 5.0);
  const SceneClutter person = OnePersonBeside(map, Pose2(2.0, 2.5, 0.0));
  std::vector<ClutterDisc> discs;
  person.discsAt(0.0, &discs);
  ASSERT_EQ(discs.size(), 1u);
  const ClutterDisc& d = discs[0];
  // A line through the person's centre is blocked, one beside it is not.
  EXPECT_TRUE(person.blocks(0.0, d.x - 2.0, d.y, d.x + 2.0, d.y));
  EXPECT_FALSE(person.blocks(0.0, d.x - 2.0, d.y + d.radius + 0.05, d.x + 2.0, d.y + d.radius + 0.05));
  EXPECT_FALSE(person.blocks(0.0, d.x + 0.5, d.y, d.x + 2.0, d.y));  // the person is behind the camera
  EXPECT_FALSE(SceneClutter().blocks(0.0, 0.0, 0.0, 1.0, 0.0));       // nobody there
}

TEST(SceneClutter, ScenarioBlockIsReadAndCheckedAndTheFactoryClutterScenarioLoads) {
  const std::string root = std::string(TAG_AMCL_SOURCE_DIR) + "/scenarios";
  const Scenario s = LoadScenario(root + "/factory_clutter.yaml");
  EXPECT_EQ(s.clutter.people, 8);
  EXPECT_EQ(s.clutter.near_robot, 3);
  EXPECT_EQ(s.clutter.objects.size(), 4u);
  EXPECT_EQ(s.clutter.cleared.size(), 2u);
  EXPECT_EQ(s.clutter.filled.size(), 1u);
  const std::string bad =
      "world: {map: ../maps/distance_sweep.yaml}\n"
      "robot: {waypoints: [[0, 3.0, 0.0, 0.0]]}\n"
      "clutter: {people: 1, near_robot: 2, walkers: 3, objects: [{x: [1, 2]}]}\n";
  try {
    ParseScenario(bad, root, "bad.yaml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_TRUE(Mentions(e.problems(), "clutter.walkers is not a known key")) << e.what();
    EXPECT_TRUE(Mentions(e.problems(), "needs x: [min, max] and y: [min, max]")) << e.what();
  }
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
