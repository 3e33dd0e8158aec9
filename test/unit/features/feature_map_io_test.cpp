// The feature map's YAML: a built map saved and loaded back unchanged, and
// every broken file refused with one line naming the file, entry and field.

#include "tag_amcl/features/feature_map_io.h"

#include <gtest/gtest.h>

#include <string>

#include "tag_amcl/features/feature_map_builder.h"
#include "testing/temp_dir.h"
#include "testing/worlds.h"

namespace tag_amcl {
namespace {

const char* kGood = R"(format: tag_amcl_feature_map
version: 1
grid: {origin: [-1.0, -2.0, 0.0], cell_size: 0.5, width: 20, height: 10}
lines:
  - {alpha: 1.5707963268, c: 2.0, start: [0.0, 2.0], end: [5.0, 2.0]}
points:
  - {x: 3.0, y: 2.0, kind: vertical_edge}
)";

// The error message LoadFeatureMap throws for `text`, or "" if it loads.
std::string LoadError(const testing::TempDir& dir, const std::string& text) {
  const std::string path = dir.writeText("map.yaml", text);
  try {
    LoadFeatureMap(path);
  } catch (const FeatureMapError& e) {
    const std::string what = e.what();
    const std::string prefix = "feature map " + path + ": ";
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    return what.substr(prefix.size());
  }
  return "";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(FeatureMapIoTest, BuiltMapRoundTrips) {
  const testing::TempDir dir;
  const FeatureMap built = BuildFeatureMap(testing::CorridorMap(), FeatureMapBuildParams{}, {{3.0, 0.1}});
  ASSERT_GT(built.lines().size(), 10u);
  ASSERT_GT(built.points().size(), 10u);
  SaveFeatureMap(built, dir.file("corridor_features.yaml"));
  const FeatureMap loaded = LoadFeatureMap(dir.file("corridor_features.yaml"));
  EXPECT_EQ(loaded.grid().width, built.grid().width);
  EXPECT_EQ(loaded.grid().height, built.grid().height);
  EXPECT_DOUBLE_EQ(loaded.grid().cell_size, built.grid().cell_size);
  EXPECT_EQ(loaded.grid().neighbourhood, built.grid().neighbourhood);
  ASSERT_EQ(loaded.lines().size(), built.lines().size());
  for (size_t k = 0; k < built.lines().size(); ++k) {
    const LineSegment& a = built.lines()[k];
    const LineSegment& b = loaded.lines()[k];
    EXPECT_NEAR(AngleDiff(a.alpha, b.alpha), 0.0, 1e-12);
    EXPECT_NEAR(a.c, b.c, 1e-9);
    EXPECT_NEAR((a.start - b.start).norm(), 0.0, 1e-9);
    EXPECT_NEAR((a.end - b.end).norm(), 0.0, 1e-9);
    EXPECT_EQ(a.inlier_count, b.inlier_count);
    EXPECT_NEAR(a.var_alpha, b.var_alpha, 1e-9 * a.var_alpha);
    EXPECT_NEAR(a.var_c, b.var_c, 1e-9 * a.var_c);
  }
  ASSERT_EQ(loaded.points().size(), built.points().size());
  for (size_t k = 0; k < built.points().size(); ++k) {
    EXPECT_NEAR((built.points()[k].position - loaded.points()[k].position).norm(), 0.0, 1e-9);
    EXPECT_EQ(built.points()[k].kind, loaded.points()[k].kind);
  }
  // The cells' contents follow from the features: the same after loading.
  for (int c = 0; c < built.grid().width * built.grid().height; ++c) {
    ASSERT_EQ(built.lineCandidates(c).size(), loaded.lineCandidates(c).size()) << c;
    ASSERT_EQ(built.pointCandidates(c).size(), loaded.pointCandidates(c).size()) << c;
  }
}

TEST(FeatureMapIoTest, HandWrittenFileLoads) {
  const testing::TempDir dir;
  EXPECT_EQ(LoadError(dir, kGood), "");
  const FeatureMap map = LoadFeatureMap(dir.file("map.yaml"));
  ASSERT_EQ(map.lines().size(), 1u);
  EXPECT_EQ(map.lines()[0].inlier_count, 0);  // optional fields default
  EXPECT_EQ(map.lines()[0].var_alpha, 0.0);
  EXPECT_EQ(map.grid().neighbourhood, 1);
  ASSERT_EQ(map.points().size(), 1u);
  EXPECT_EQ(map.points()[0].kind, MapPointKind::kVerticalEdge);
}

TEST(FeatureMapIoTest, BrokenFilesAreRefusedWithTheReason) {
  const testing::TempDir dir;
  try {
    LoadFeatureMap(dir.file("missing.yaml"));
    FAIL() << "a missing file loaded";
  } catch (const FeatureMapError& e) {
    EXPECT_EQ(std::string(e.what()),
              "feature map " + dir.file("missing.yaml") + ": file does not exist or cannot be read");
  }
  EXPECT_EQ(LoadError(dir, "lines: [ {alpha: 1").rfind("is not valid YAML: ", 0), 0u);
  EXPECT_EQ(LoadError(dir, "- 1\n- 2\n"), "top level must be a mapping");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "format: tag_amcl_feature_map", "format: other")),
            "field 'format' must be tag_amcl_feature_map");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "version: 1", "version: 7")), "version 7 is not supported (only 1)");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "cell_size: 0.5, ", "")), "grid: missing field 'cell_size'");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "width: 20", "width: 0")), "grid.width (0) must be >= 1");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "origin: [-1.0, -2.0, 0.0]", "origin: [-1.0, -2.0]")),
            "grid: field 'origin' must be a list of 3 numbers");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "alpha: 1.5707963268, ", "")), "lines[0]: missing field 'alpha'");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "c: 2.0", "c: two")), "lines[0]: field 'c' must be a number");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "end: [5.0, 2.0]", "end: [5.0, 2.3]")),
            "lines[0]: end is 0.3 m off the line alpha/c (at most 0.01)");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "kind: vertical_edge", "kind: door")),
            "points[0]: kind 'door' must be corner, line_end or vertical_edge");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "y: 2.0, ", "")), "points[0]: missing field 'y'");
  EXPECT_EQ(LoadError(dir, Replace(kGood, "  - {x: 3.0, y: 2.0, kind: vertical_edge}", "  - 5")),
            "points[0]: must be a mapping");
}

TEST(FeatureMapIoTest, UnwritablePathIsReported) {
  const FeatureMap map(FeatureGrid{Pose2(), 0.5, 2, 2, 1}, {}, {});
  EXPECT_THROW(SaveFeatureMap(map, "/nonexistent_dir/x.yaml"), FeatureMapError);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
