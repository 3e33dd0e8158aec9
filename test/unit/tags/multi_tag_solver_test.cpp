#include "tag_amcl/tags/multi_tag_solver.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tag_amcl/tags/dual_tag_solver.h"
#include "testing/pose_matchers.h"
#include "unit/tags/tag_test_helpers.h"

namespace tag_amcl {
namespace {

using testing::MapTag;
using testing::Observe;

bool Contains(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

// A map of `n` tags scattered within 5 m of `truth`, at least 0.5 m apart,
// and what a perfect detector sees of them.
void Scatter(Rng& rng, const Pose2& truth, int n, TagMap* map, std::vector<TagObservation>* seen) {
  std::vector<TagMapEntry> placed;
  while (static_cast<int>(placed.size()) < n) {
    const TagMapEntry e = MapTag(static_cast<int>(placed.size()), truth.x + rng.uniform(-3.5, 3.5),
                                 truth.y + rng.uniform(-3.5, 3.5));
    bool far = true;
    for (const TagMapEntry& p : placed) far = far && std::hypot(p.x - e.x, p.y - e.y) >= 0.5;
    if (!far) continue;
    placed.push_back(e);
    map->add(e);
    seen->push_back(Observe(e, truth));
  }
}

TEST(MultiTagSolverTest, ExactOnNoiseFreeInput) {
  const TagSolverParams params;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    Rng rng(seed);
    const Pose2 truth(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-M_PI, M_PI));
    TagMap map;
    std::vector<TagObservation> seen;
    const int n = 2 + static_cast<int>(seed % 6);
    Scatter(rng, truth, n, &map, &seen);
    const TagPoseSolution s = SolveMultiTag(seen, map, params, rng);
    ASSERT_TRUE(s.ok) << "seed " << seed << ": " << s.why_not;
    EXPECT_POSE_NEAR(s.base_in_map, truth, 1e-9, 1e-9) << "seed " << seed;
    EXPECT_EQ(s.used_ids.size(), static_cast<size_t>(n));
    EXPECT_TRUE(s.rejected_ids.empty());
    EXPECT_LT(s.rms_residual, 1e-9);
    EXPECT_GT(s.covariance.determinant(), 0.0);
  }
}

TEST(MultiTagSolverTest, TwoTagsAreTheDualTagSolution) {
  TagMap map;
  map.add(MapTag(2, 0.7, 4.0));
  map.add(MapTag(3, 1.3, 4.0));
  const Pose2 truth(1.0, 1.0, M_PI / 2);
  std::vector<TagObservation> seen = {Observe(*map.find(2), truth), Observe(*map.find(3), truth)};
  seen[1].position_in_base.x() += 0.01;  // a little noise
  Rng rng(1);
  const TagPoseSolution multi = SolveMultiTag(seen, map, TagSolverParams(), rng);
  const TagPoseSolution dual = SolveDualTag(seen[0], *map.find(2), seen[1], *map.find(3));
  ASSERT_TRUE(multi.ok && dual.ok);
  EXPECT_POSE_NEAR(multi.base_in_map, dual.base_in_map, 1e-12, 1e-12);
  EXPECT_TRUE(multi.covariance.isApprox(dual.covariance, 1e-9));
}

// Four tags of two stations; tag 7's map entry is 1 m off. Every pair with
// tag 7 fails baseline gating or gets few inliers; the pose comes from the
// other three, exactly.
TEST(MultiTagSolverTest, RansacRecoversThePoseWithOneOutlierAmongFour) {
  const Pose2 truth(5.0, 6.0, M_PI / 2 + 0.2);
  const TagMapEntry tags[] = {MapTag(4, 4.7, 9.0), MapTag(5, 5.3, 9.0), MapTag(6, 6.7, 9.0),
                              MapTag(7, 7.3, 9.0)};
  TagMap map;
  std::vector<TagObservation> seen;
  for (const TagMapEntry& t : tags) {
    seen.push_back(Observe(t, truth));
    TagMapEntry entry = t;
    if (t.id == 7) entry.x += 1.0;
    map.add(entry);
  }
  for (uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(seed);
    const TagPoseSolution s = SolveMultiTag(seen, map, TagSolverParams(), rng);
    ASSERT_TRUE(s.ok) << s.why_not;
    EXPECT_POSE_NEAR(s.base_in_map, truth, 1e-9, 1e-9);
    EXPECT_EQ(s.used_ids.size(), 3u);
    EXPECT_EQ(s.rejected_ids, std::vector<int>{7});
  }
}

// More pairs than ransac_max_iterations: pairs are drawn with the seeded Rng.
TEST(MultiTagSolverTest, RansacSamplesPairsWhenThereAreMany) {
  Rng rng(7);
  const Pose2 truth(-3.0, 2.0, -2.5);
  TagMap map;
  std::vector<TagObservation> seen;
  Scatter(rng, truth, 8, &map, &seen);
  seen[3].position_in_base += Eigen::Vector2d(0.7, -0.7);  // a misdetection
  TagSolverParams params;
  params.ransac_max_iterations = 20;  // 28 pairs
  const TagPoseSolution s = SolveMultiTag(seen, map, params, rng);
  ASSERT_TRUE(s.ok) << s.why_not;
  EXPECT_POSE_NEAR(s.base_in_map, truth, 1e-9, 1e-9);
  EXPECT_EQ(s.rejected_ids, std::vector<int>{3});
}

TEST(MultiTagSolverTest, CovarianceGrowsWithTheResidual) {
  const Pose2 truth(0.0, 0.0, 0.0);
  TagMap map;
  const TagMapEntry tags[] = {MapTag(0, 3.0, -1.0), MapTag(1, 3.0, 0.0), MapTag(2, 3.0, 1.0),
                              MapTag(3, 4.0, 0.5)};
  std::vector<TagObservation> exact, noisy;
  for (const TagMapEntry& t : tags) {
    map.add(t);
    exact.push_back(Observe(t, truth));
  }
  noisy = exact;
  // Offsets of 4-6 cm, well above sigma (about 2.5 cm) but inliers.
  const double offsets[][2] = {{0.05, 0.0}, {-0.04, 0.05}, {0.0, -0.06}, {-0.05, 0.04}};
  for (size_t k = 0; k < noisy.size(); ++k) {
    noisy[k].position_in_base += Eigen::Vector2d(offsets[k][0], offsets[k][1]);
  }
  Rng rng(3);
  const TagPoseSolution a = SolveMultiTag(exact, map, TagSolverParams(), rng);
  const TagPoseSolution b = SolveMultiTag(noisy, map, TagSolverParams(), rng);
  ASSERT_TRUE(a.ok && b.ok) << a.why_not << b.why_not;
  EXPECT_EQ(b.used_ids.size(), 4u);
  EXPECT_GT(b.rms_residual, 0.02);
  EXPECT_GT(b.covariance.trace(), 1.5 * a.covariance.trace());
}

TEST(MultiTagSolverTest, CovarianceGrowsWithRange) {
  TagMap map;
  for (int k = 0; k < 4; ++k) map.add(MapTag(k, -0.9 + 0.6 * k, 0.0));
  double previous = 0.0;
  for (double range : {1.0, 2.0, 4.0, 6.0}) {
    const Pose2 truth(0.0, -range, M_PI / 2);
    std::vector<TagObservation> seen;
    for (const TagMapEntry& e : map.entries()) seen.push_back(Observe(e, truth));
    Rng rng(1);
    const TagPoseSolution s = SolveMultiTag(seen, map, TagSolverParams(), rng);
    ASSERT_TRUE(s.ok) << s.why_not;
    EXPECT_GT(s.covariance.trace(), previous) << "range " << range;
    previous = s.covariance.trace();
  }
}

TEST(MultiTagSolverTest, RefusesWithTheReason) {
  TagMap map;
  map.add(MapTag(0, 0.0, 0.0));
  map.add(MapTag(1, 0.6, 0.0));
  const Pose2 truth(0.3, -2.0, M_PI / 2);
  Rng rng(1);
  TagObservation unknown = Observe(MapTag(9, 5, 5), truth);
  TagPoseSolution s = SolveMultiTag({Observe(*map.find(0), truth), unknown}, map,
                                    TagSolverParams(), rng);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not, "1 usable known tag(s): the positions of at least two are needed");
  TagSolverParams params;
  params.max_range = 1.5;
  s = SolveMultiTag({Observe(*map.find(0), truth), Observe(*map.find(1), truth)}, map, params,
                    rng);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not,
            "0 usable known tag(s): the positions of at least two are needed; tag 0 at range "
            "2.02237 m is beyond max_range (1.5 m); tag 1 at range 2.02237 m is beyond "
            "max_range (1.5 m)");
  EXPECT_TRUE(Contains(s.rejected_ids, 0) && Contains(s.rejected_ids, 1));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
