// Tests include/tag_amcl/tags/tag_frame_localizer.h on raw C920 frames
// rendered by the simulator (unit/tags/rendered_tag_scene.h) through the
// real detector: the dual-tag solution and the station sighting, an unknown
// tag, a moved tag gated out, a wrong map entry left out by the multi-tag
// solver, and frames without enough tags; plus its parameter checks.
#include "tag_amcl/tags/tag_frame_localizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "tag_amcl/tags/dual_tag_solver.h"
#include "testing/pose_matchers.h"
#include "unit/tags/rendered_tag_scene.h"
#include "unit/tags/tag_test_helpers.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;

const double kDeg = M_PI / 180.0;

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Station M1: tags 1 and 2 at 0.45 m (the camera's height), 0.5 m apart,
// 0.3 m in front of the wall x = 0, facing +x. Tag 3 (station M2) 0.5 m
// left of tag 1; tag 7 is not in any tag map of these tests.
testing::RenderedTagScene& Scene() {
  static testing::RenderedTagScene scene({testing::Tag(1, Pose3{0.3, 0.25, 0.45, 0, 0, 0}),
                                          testing::Tag(2, Pose3{0.3, -0.25, 0.45, 0, 0, 0}),
                                          testing::Tag(3, Pose3{0.3, 0.75, 0.45, 0, 0, 0}),
                                          testing::Tag(7, Pose3{0.3, -0.75, 0.45, 0, 0, 0})});
  return scene;
}

// base_link 2.1 m from the tags, camera 2.0 m, turned a little.
const Pose2 kBase(2.4, 0.1, M_PI - 0.05);
// The station frame of M1 in the map: tags' midpoint, x towards the robot.
const Pose2 kStationM1(0.3, 0.0, 0.0);

// One rendered frame, shared (rendering is the slow part).
const cv::Mat& Frame() {
  static const cv::Mat frame = Scene().render(kBase, 1);
  return frame;
}

TagMapEntry Entry(int id, double x, double y, const std::string& station) {
  TagMapEntry e = testing::MapTag(id, x, y);
  e.station = station;
  return e;
}

TagMap MapOf(const std::vector<TagMapEntry>& entries) {
  TagMap map;
  for (const TagMapEntry& e : entries) map.add(e);
  return map;
}

TagFrameResult Process(const TagMap& map, const cv::Mat& frame = Frame()) {
  TagFrameLocalizer localizer(map, TagFrameLocalizerParams{}, Scene().calibration());
  return localizer.process(frame, testing::C920OpticalInBase());
}

const TagRecord* Record(const TagFrameResult& r, int id) {
  for (const TagRecord& t : r.tags)
    if (t.detection.id == id) return &t;
  return nullptr;
}

TEST(TagFrameLocalizer, TwoTagsOfAStationGiveTheDualTagPoseAndTheStation) {
  // Tags 3 and 7 are in view but not in this map.
  const TagFrameResult r = Process(MapOf({Entry(1, 0.3, 0.25, "M1"), Entry(2, 0.3, -0.25, "M1")}));
  ASSERT_EQ(r.tags.size(), 4u);
  ASSERT_TRUE(r.solution.ok) << r.solution.why_not;
  EXPECT_EQ(r.solver, "dual");
  EXPECT_TRUE(PoseNear(r.solution.base_in_map, kBase, 0.02, 1.0 * kDeg));
  EXPECT_EQ(r.solution.used_ids, (std::vector<int>{1, 2}));
  // A real covariance: symmetric positive definite, and the dual-tag
  // solver's for the two measured observations.
  EXPECT_TRUE(r.solution.covariance.isApprox(r.solution.covariance.transpose()));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(r.solution.covariance).eigenvalues().minCoeff(), 0.0);
  ASSERT_NE(Record(r, 1), nullptr);
  ASSERT_NE(Record(r, 2), nullptr);
  const TagPoseSolution direct = SolveDualTag(Record(r, 1)->observation, Entry(1, 0.3, 0.25, "M1"),
                                              Record(r, 2)->observation, Entry(2, 0.3, -0.25, "M1"),
                                              TagFrameLocalizerParams{}.solver);
  ASSERT_TRUE(direct.ok);
  EXPECT_TRUE(PoseNear(direct.base_in_map, r.solution.base_in_map, 1e-9));
  EXPECT_TRUE(direct.covariance.isApprox(r.solution.covariance, 1e-9));

  for (int id : {1, 2}) {
    const TagRecord* t = Record(r, id);
    ASSERT_NE(t, nullptr) << "tag " << id;
    EXPECT_TRUE(t->known);
    EXPECT_EQ(t->station, "M1");
    EXPECT_TRUE(t->measured);
    EXPECT_TRUE(t->used);
    EXPECT_EQ(t->reason, "");
    EXPECT_LT(t->reprojection_error, 2.0);
    EXPECT_GT(t->position_sigma, 0.0);
    // Its floor position in base_link against the truth, within 2 cm.
    const Pose2 truth = kBase.inverse() * Pose2(0.3, id == 1 ? 0.25 : -0.25, 0.0);
    EXPECT_LT((t->observation.position_in_base - Eigen::Vector2d(truth.x, truth.y)).norm(), 0.02) << "tag " << id;
    EXPECT_NEAR(t->observation.range(), std::hypot(truth.x, truth.y), 0.02);
  }
  ASSERT_EQ(r.stations.size(), 1u);
  const StationSighting& m1 = r.stations[0];
  EXPECT_EQ(m1.station, "M1");
  EXPECT_EQ(m1.tag_ids, (std::vector<int>{1, 2}));
  EXPECT_TRUE(PoseNear(m1.station_in_base, kBase.inverse() * kStationM1, 0.02, 1.5 * kDeg));
  EXPECT_GT(m1.covariance(2, 2), 0.0);

  const Pose2 e = Between(kBase, r.solution.base_in_map);
  const Pose2 es = Between(kBase.inverse() * kStationM1, m1.station_in_base);
  std::printf("dual: error %.1f mm, %.2f deg; station M1: %.1f mm, %.2f deg\n", 1e3 * std::hypot(e.x, e.y),
              std::fabs(e.yaw) / kDeg, 1e3 * std::hypot(es.x, es.y), std::fabs(es.yaw) / kDeg);
}

TEST(TagFrameLocalizer, AnUnknownTagIsRecordedAndNotUsed) {
  const TagFrameResult r = Process(MapOf({Entry(1, 0.3, 0.25, "M1"), Entry(2, 0.3, -0.25, "M1")}));
  for (int id : {3, 7}) {
    const TagRecord* t = Record(r, id);
    ASSERT_NE(t, nullptr) << "tag " << id << " not detected";
    EXPECT_FALSE(t->known);
    EXPECT_FALSE(t->measured);
    EXPECT_FALSE(t->used);
    EXPECT_EQ(t->reason, "not in the tag map");
    EXPECT_EQ(t->station, "");
  }
  ASSERT_TRUE(r.solution.ok);
  EXPECT_EQ(r.solver, "dual");
}

TEST(TagFrameLocalizer, ATagMovedOneMetreGatesThePairAndGivesNoSeed) {
  // Tag 2's map entry is 1 m from where it is: the map baseline is 1.5 m,
  // the observed one 0.5 m.
  const TagFrameResult r = Process(MapOf({Entry(1, 0.3, 0.25, "M1"), Entry(2, 0.3, -1.25, "M1")}));
  EXPECT_FALSE(r.solution.ok);
  EXPECT_EQ(r.solver, "dual");
  EXPECT_TRUE(Contains(r.solution.why_not, "baseline")) << r.solution.why_not;
  EXPECT_TRUE(Contains(r.solution.why_not, "differs from the map baseline 1.5 m")) << r.solution.why_not;
  for (int id : {1, 2}) {
    const TagRecord* t = Record(r, id);
    ASSERT_NE(t, nullptr);
    EXPECT_TRUE(t->known);
    EXPECT_TRUE(t->measured);
    EXPECT_FALSE(t->used);
    EXPECT_EQ(t->reason, r.solution.why_not) << "tag " << id;
  }
  // The station's pose relative to the robot needs no map: still measured.
  ASSERT_EQ(r.stations.size(), 1u);
  EXPECT_TRUE(PoseNear(r.stations[0].station_in_base, kBase.inverse() * kStationM1, 0.02, 1.5 * kDeg));
}

TEST(TagFrameLocalizer, AWrongMapEntryAmongThreeIsLeftOutByTheMultiTagSolver) {
  // Tag 3's map entry is 1 m off (y 1.75 instead of 0.75).
  const TagFrameResult r =
      Process(MapOf({Entry(1, 0.3, 0.25, "M1"), Entry(2, 0.3, -0.25, "M1"), Entry(3, 0.3, 1.75, "M2")}));
  ASSERT_TRUE(r.solution.ok) << r.solution.why_not;
  EXPECT_EQ(r.solver, "multi");
  EXPECT_EQ(r.solution.used_ids, (std::vector<int>{1, 2}));
  EXPECT_TRUE(PoseNear(r.solution.base_in_map, kBase, 0.02, 1.0 * kDeg));
  const TagRecord* wrong = Record(r, 3);
  ASSERT_NE(wrong, nullptr);
  EXPECT_TRUE(wrong->known);
  EXPECT_TRUE(wrong->measured);
  EXPECT_FALSE(wrong->used);
  // "inconsistent with the other tags: <residual> m from its map position
  // (inlier_distance 0.1 m)", the residual about the 1 m it was moved.
  const std::string prefix = "inconsistent with the other tags: ";
  ASSERT_EQ(wrong->reason.rfind(prefix, 0), 0u) << wrong->reason;
  EXPECT_TRUE(Contains(wrong->reason, " m from its map position (inlier_distance 0.1 m)")) << wrong->reason;
  const double residual = std::stod(wrong->reason.substr(prefix.size()));
  EXPECT_NEAR(residual, 1.0, 0.03) << wrong->reason;
  for (int id : {1, 2}) {
    ASSERT_NE(Record(r, id), nullptr);
    EXPECT_TRUE(Record(r, id)->used);
  }
  // M2 has one tag in view: no sighting of it.
  ASSERT_EQ(r.stations.size(), 1u);
  EXPECT_EQ(r.stations[0].station, "M1");
}

TEST(TagFrameLocalizer, ThreeCorrectTagsUseAll) {
  const TagFrameResult r =
      Process(MapOf({Entry(1, 0.3, 0.25, "M1"), Entry(2, 0.3, -0.25, "M1"), Entry(3, 0.3, 0.75, "M2")}));
  ASSERT_TRUE(r.solution.ok) << r.solution.why_not;
  EXPECT_EQ(r.solver, "multi");
  EXPECT_EQ(r.solution.used_ids.size(), 3u);
  EXPECT_TRUE(PoseNear(r.solution.base_in_map, kBase, 0.02, 1.0 * kDeg));
}

TEST(TagFrameLocalizer, ATagBeyondMaxRangeSaysSo) {
  // Ranges from base_link: tag 1 2.11 m, 2 2.13 m, 3 2.20 m, 7 2.27 m; all
  // four map entries right, max_range 2.23 m leaves tag 7 out.
  TagFrameLocalizerParams params;
  params.solver.max_range = 2.23;
  TagFrameLocalizer localizer(MapOf({Entry(1, 0.3, 0.25, "M1"), Entry(2, 0.3, -0.25, "M1"),
                                     Entry(3, 0.3, 0.75, "M2"), Entry(7, 0.3, -0.75, "M2")}),
                              params, Scene().calibration());
  const TagFrameResult r = localizer.process(Frame(), testing::C920OpticalInBase());
  ASSERT_TRUE(r.solution.ok) << r.solution.why_not;
  EXPECT_EQ(r.solver, "multi");
  EXPECT_EQ(r.solution.used_ids.size(), 3u);
  const TagRecord* far = Record(r, 7);
  ASSERT_NE(far, nullptr);
  EXPECT_TRUE(far->measured);
  EXPECT_FALSE(far->used);
  EXPECT_TRUE(Contains(far->reason, "beyond max_range (2.23 m)")) << far->reason;
  EXPECT_FALSE(Contains(far->reason, "inconsistent")) << far->reason;
}

TEST(TagFrameLocalizer, OneKnownTagIsRefusedWithTheReason) {
  // Only tag 1 of the four in view is in this map (tag 9 is not in view).
  const TagFrameResult r = Process(MapOf({Entry(1, 0.3, 0.25, "M1"), Entry(9, 5.0, 2.0, "M9")}));
  EXPECT_FALSE(r.solution.ok);
  EXPECT_EQ(r.solver, "");
  EXPECT_TRUE(Contains(r.solution.why_not, "1 known tag(s) measured in this frame")) << r.solution.why_not;
  const TagRecord* one = Record(r, 1);
  ASSERT_NE(one, nullptr);
  EXPECT_TRUE(one->measured);
  EXPECT_FALSE(one->used);
  EXPECT_EQ(one->reason, r.solution.why_not);
  EXPECT_TRUE(r.stations.empty());
}

TEST(TagFrameLocalizer, NoTagInViewIsRefusedWithTheReason) {
  // Facing the far, empty wall.
  const cv::Mat away = Scene().render(Pose2(2.4, 0.1, 0.0), 1);
  const TagFrameResult r = Process(MapOf({Entry(1, 0.3, 0.25, "M1"), Entry(2, 0.3, -0.25, "M1")}), away);
  EXPECT_TRUE(r.tags.empty());
  EXPECT_FALSE(r.solution.ok);
  EXPECT_EQ(r.solver, "");
  EXPECT_TRUE(Contains(r.solution.why_not, "0 known tag(s) measured in this frame")) << r.solution.why_not;
  EXPECT_TRUE(r.stations.empty());
}

TEST(TagFrameLocalizer, ValidatesItsParametersAndRefusesAnEmptyTagMap) {
  EXPECT_TRUE(ValidateTagFrameLocalizerParams(TagFrameLocalizerParams{}).empty());
  TagFrameLocalizerParams p;
  p.max_reprojection_error = 0.0;
  p.detector.nthreads = 0;
  const auto errors = ValidateTagFrameLocalizerParams(p);
  ASSERT_EQ(errors.size(), 2u);
  bool reprojection = false, threads = false;
  for (const auto& e : errors) {
    reprojection |= Contains(e, "max_reprojection_error (0) must be > 0 px");
    threads |= Contains(e, "nthreads (0)");
  }
  EXPECT_TRUE(reprojection && threads);
  // The detector's family is not checked: the tag map chooses it.
  TagFrameLocalizerParams any_family;
  any_family.detector.family = "no_such_family";
  EXPECT_TRUE(ValidateTagFrameLocalizerParams(any_family).empty());

  try {
    TagFrameLocalizer localizer(TagMap(), TagFrameLocalizerParams{}, Scene().calibration());
    FAIL() << "no exception for an empty tag map";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(Contains(e.what(), "the tag map has no tags")) << e.what();
  }
  EXPECT_THROW(TagFrameLocalizer(MapOf({Entry(1, 0.3, 0.25, "M1")}), p, Scene().calibration()),
               std::invalid_argument);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
