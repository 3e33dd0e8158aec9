// Tests src/filter/beam_endpoint_codes.h (internal): the endpoint lookup the
// likelihood-field models share.
#include "filter/beam_endpoint_codes.h"

#include <gtest/gtest.h>

#include <vector>

#include "tag_amcl/common/random.h"
#include "testing/scan_simulator.h"

namespace tag_amcl {
namespace {

using testing::MakeBeams;

OccupancyMap RandomMap(int w, int h, double res, const Pose2& origin, uint64_t seed) {
  Rng rng(seed);
  std::vector<int8_t> cells(static_cast<size_t>(w) * h, 0);
  for (auto& c : cells) c = rng.uniform() < 0.05 ? 100 : 0;
  return OccupancyMap(w, h, res, origin, std::move(cells));
}

// Reference: world endpoint -> cell through OccupancyMap::worldToCell.
uint16_t ReferenceCode(const OccupancyMap& map, const LikelihoodField& field, const Pose2& base,
                       double ex, double ey) {
  double wx, wy;
  base.transformPoint(ex, ey, &wx, &wy);
  int i, j;
  map.worldToCell(wx, wy, &i, &j);
  return map.inBounds(i, j) ? field.code(i, j) : field.maxCode();
}

TEST(ForEachEndpointCode, MatchesWorldToCellWithOriginYaw) {
  const OccupancyMap map = RandomMap(50, 40, 0.05, Pose2(1.0, -2.0, 0.7), 3);
  const LikelihoodField field(map, 1.0);
  const internal::GridView grid(field);
  Rng rng(4);
  std::vector<std::pair<double, double>> rb;
  for (int b = 0; b < 40; ++b) rb.emplace_back(rng.uniform(0.1, 2.0), rng.uniform(-M_PI, M_PI));
  const SelectedBeams beams = MakeBeams(rb, 10.0);
  int mismatches = 0, inside = 0;
  for (int k = 0; k < 200; ++k) {
    // Base poses over and around the map.
    const Pose2 base = map.origin() * Pose2(rng.uniform(-0.5, 3.0), rng.uniform(-0.5, 2.5), rng.uniform(-M_PI, M_PI));
    internal::ForEachEndpointCode(grid, beams, base, [&](int b, uint16_t code) {
      const uint16_t expected = ReferenceCode(map, field, base, beams.end_x[b], beams.end_y[b]);
      inside += expected != field.maxCode() || code != field.maxCode();
      // float arithmetic may put an endpoint within ~1e-5 cell of a border
      // in the neighbouring cell: allow a handful of such cases.
      mismatches += code != expected;
    });
  }
  EXPECT_GT(inside, 1000);
  EXPECT_LE(mismatches, 5);
}

TEST(ForEachEndpointCode, SlightlyNegativeGridCoordinatesAreOutside) {
  // Cell (0, 0) is occupied; an endpoint at grid (-0.3 cells, 0.5 cells)
  // would truncate to cell 0 but lies off the map.
  std::vector<int8_t> cells(10 * 10, 0);
  cells[0] = 100;
  const OccupancyMap map(10, 10, 0.1, Pose2(), std::move(cells));
  const LikelihoodField field(map, 2.0);
  const internal::GridView grid(field);
  const SelectedBeams beams = MakeBeams({{0.0, 0.0}}, 10.0);
  std::vector<uint16_t> seen;
  auto collect = [&seen](int, uint16_t code) { seen.push_back(code); };
  internal::ForEachEndpointCode(grid, beams, Pose2(-0.03, 0.05, 0), collect);
  internal::ForEachEndpointCode(grid, beams, Pose2(0.05, -0.03, 0), collect);
  internal::ForEachEndpointCode(grid, beams, Pose2(0.05, 0.05, 0), collect);
  internal::ForEachEndpointCode(grid, beams, Pose2(1.0, 0.05, 0), collect);  // x = width: outside
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen[0], field.maxCode());
  EXPECT_EQ(seen[1], field.maxCode());
  EXPECT_EQ(seen[2], 0);
  EXPECT_EQ(seen[3], field.maxCode());
}

// Found by fuzz_laser_scan (test/fuzz/corpus/fuzz_laser_scan/crash-bfb47f3e): a
// scan with a huge range_max scores an endpoint 5e17 cells away, which was
// cast to int before the inside test (UB). Now it is only compared.
TEST(ForEachEndpointCode, EndpointsFarBeyondIntRangeAreOutside) {
  const OccupancyMap map(10, 10, 0.1, Pose2(), std::vector<int8_t>(100, 0));
  const LikelihoodField field(map, 2.0);
  const internal::GridView grid(field);
  const SelectedBeams beams = MakeBeams({{2.6e16, 0.0}, {2.6e16, 3.0}}, 1e25);
  std::vector<uint16_t> seen;
  internal::ForEachEndpointCode(grid, beams, Pose2(0.5, 0.5, 0), [&seen](int, uint16_t code) { seen.push_back(code); });
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], field.maxCode());
  EXPECT_EQ(seen[1], field.maxCode());
}

TEST(ForEachEndpointCode, VisitsBeamsInOrder) {
  const OccupancyMap map(4, 1, 1.0, Pose2(), {100, 0, 0, 0});
  const LikelihoodField field(map, 10.0);
  const internal::GridView grid(field);
  const SelectedBeams beams = MakeBeams({{0.5, 0.0}, {1.5, 0.0}, {3.5, 0.0}}, 10.0);
  std::vector<int> order;
  std::vector<uint16_t> codes;
  internal::ForEachEndpointCode(grid, beams, Pose2(0.0, 0.5, 0.0), [&](int b, uint16_t code) {
    order.push_back(b);
    codes.push_back(code);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(codes, (std::vector<uint16_t>{0, 1000, 3000}));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
