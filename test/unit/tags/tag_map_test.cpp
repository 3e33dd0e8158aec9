#include "tag_amcl/tags/tag_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/sim/simulator.h"
#include "testing/temp_dir.h"

namespace tag_amcl {
namespace {

using ::tag_amcl::testing::TempDir;

// The message LoadTagMap throws for `yaml` (fails the test when it loads).
std::string LoadError(const TempDir& dir, const std::string& yaml) {
  const std::string path = dir.writeText("tags.yaml", yaml);
  try {
    LoadTagMap(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded without error:\n" << yaml;
  return "";
}

TEST(TagMapTest, LoadsEntriesWithDefaults) {
  TempDir dir;
  const std::string path = dir.writeText("tags.yaml",
                                         "tags:\n"
                                         "  - {id: 3, size: 0.16, x: 1.5, y: -2, yaw: \"90deg\"}\n"
                                         "  - {id: 3, family: tag25h9, size: 0.1, x: 0, y: 1,\n"
                                         "     z: 0.45, yaw: -1.5, station: M1}\n");
  const TagMap map = LoadTagMap(path);
  ASSERT_EQ(map.size(), 2u);
  const TagMapEntry* a = map.find(3);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->family, "tag36h11");
  EXPECT_DOUBLE_EQ(a->size, 0.16);
  EXPECT_DOUBLE_EQ(a->x, 1.5);
  EXPECT_DOUBLE_EQ(a->y, -2.0);
  EXPECT_DOUBLE_EQ(a->z, 0.0);
  EXPECT_NEAR(a->yaw, M_PI / 2, 1e-12);
  EXPECT_EQ(a->station, "");
  const TagMapEntry* b = map.find(3, "tag25h9");
  ASSERT_NE(b, nullptr);
  EXPECT_DOUBLE_EQ(b->z, 0.45);
  EXPECT_DOUBLE_EQ(b->yaw, -1.5);
  EXPECT_EQ(b->station, "M1");
  EXPECT_EQ(map.find(4), nullptr);
  EXPECT_EQ(map.find(3, "tag16h5"), nullptr);
}

TEST(TagMapTest, MissingFile) {
  try {
    LoadTagMap("/nonexistent/tags.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/tags.yaml: file does not exist or cannot be read");
  }
}

TEST(TagMapTest, BrokenYaml) {
  TempDir dir;
  EXPECT_NE(LoadError(dir, "tags: [ {id: 1, size: 0.1\n").find("is not valid YAML"),
            std::string::npos);
}

TEST(TagMapTest, DuplicateIdInOneFamily) {
  TempDir dir;
  const std::string e = LoadError(dir,
                                  "tags:\n"
                                  "  - {id: 5, size: 0.16, x: 0, y: 0, yaw: 0}\n"
                                  "  - {id: 5, size: 0.16, x: 1, y: 0, yaw: 0}\n");
  EXPECT_NE(e.find("tags[1] (id 5): id 5 (tag36h11) is a duplicate of tags[0]"), std::string::npos)
      << e;
}

TEST(TagMapTest, MissingSize) {
  TempDir dir;
  const std::string e = LoadError(dir, "tags:\n  - {id: 2, x: 0, y: 0, yaw: 0}\n");
  EXPECT_NE(e.find("tags[0] (id 2).size is required"), std::string::npos) << e;
}

TEST(TagMapTest, NonPositiveSize) {
  TempDir dir;
  const std::string e = LoadError(dir, "tags:\n  - {id: 2, size: 0, x: 0, y: 0, yaw: 0}\n");
  EXPECT_NE(e.find("tags[0] (id 2).size (0) must be > 0"), std::string::npos) << e;
}

TEST(TagMapTest, UnknownFamily) {
  TempDir dir;
  const std::string e =
      LoadError(dir, "tags:\n  - {id: 2, family: tag99h1, size: 0.1, x: 0, y: 0, yaw: 0}\n");
  EXPECT_NE(e.find("tags[0] (id 2).family 'tag99h1' is unknown (known: tag36h11, tag25h9, "
                   "tag16h5, tagStandard41h12)"),
            std::string::npos)
      << e;
}

TEST(TagMapTest, NonFiniteNumbers) {
  TempDir dir;
  const std::string e = LoadError(dir, "tags:\n  - {id: 2, size: .inf, x: .nan, y: 0, yaw: 0}\n");
  EXPECT_NE(e.find("tags[0] (id 2).size must be finite, got inf"), std::string::npos) << e;
  EXPECT_NE(e.find("tags[0] (id 2).x must be finite, got nan"), std::string::npos) << e;
}

TEST(TagMapTest, NonNumericYaw) {
  TempDir dir;
  const std::string e = LoadError(dir, "tags:\n  - {id: 2, size: 0.1, x: 0, y: 0, yaw: north}\n");
  EXPECT_NE(e.find("tags[0] (id 2).yaw must be a number (rad) or \"<degrees>deg\", got 'north'"),
            std::string::npos)
      << e;
}

TEST(TagMapTest, OneLinePerProblem) {
  TempDir dir;
  const std::string path = dir.writeText("tags.yaml",
                                         "tags:\n"
                                         "  - {id: 1, x: 0, y: 0, yaw: 0}\n"
                                         "  - {id: 2, family: foo, size: 0.1, x: 0, y: 0, yaw: 0}\n"
                                         "  - {id: 3, size: 0.1, x: 0, y: 0, yaw: 0, colour: red}\n");
  try {
    LoadTagMap(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 2) << message;
    size_t lines = 0;
    for (size_t at = 0; at != std::string::npos; at = message.find('\n', at + 1)) {
      EXPECT_EQ(message.compare(at == 0 ? 0 : at + 1, path.size(), path), 0) << message;
      ++lines;
    }
    EXPECT_EQ(lines, 3u);
    EXPECT_NE(message.find("unknown key 'colour'"), std::string::npos) << message;
  }
}

TEST(TagMapTest, AddRefusesDuplicate) {
  TagMap map;
  TagMapEntry e;
  e.id = 1;
  e.size = 0.1;
  map.add(e);
  EXPECT_THROW(map.add(e), std::invalid_argument);
  e.family = "tag16h5";
  EXPECT_NO_THROW(map.add(e));
}

// Every shipped tag map loads (config/tags/*.yaml).
TEST(TagMapTest, ShippedConfigsLoad) {
  const std::filesystem::path dir = std::filesystem::path(TAG_AMCL_SOURCE_DIR) / "config" / "tags";
  int files = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    if (f.path().extension() != ".yaml") continue;
    SCOPED_TRACE(f.path().string());
    ++files;
    TagMap map;
    ASSERT_NO_THROW(map = LoadTagMap(f.path().string()));
    EXPECT_FALSE(map.empty());
  }
  EXPECT_GE(files, 1);
}

// config/tags/factory.yaml holds exactly the tags of the simulated factory world.
TEST(TagMapTest, FactoryMatchesTheFactoryWorld) {
  const std::string root = TAG_AMCL_SOURCE_DIR;
  const TagMap map = LoadTagMap(root + "/config/tags/factory.yaml");
  const Simulator sim(LoadScenario(root + "/scenarios/factory.yaml"));
  const auto& tags = sim.world().tags();
  ASSERT_EQ(map.size(), tags.size());
  for (const WorldTag& t : tags) {
    SCOPED_TRACE("tag " + std::to_string(t.id));
    const TagMapEntry* e = map.find(t.id, t.family);
    ASSERT_NE(e, nullptr);
    EXPECT_NEAR(e->x, t.tag_in_map.translation().x(), 1e-9);
    EXPECT_NEAR(e->y, t.tag_in_map.translation().y(), 1e-9);
    EXPECT_NEAR(e->z, t.tag_in_map.translation().z(), 1e-9);
    EXPECT_DOUBLE_EQ(e->size, t.size);
    EXPECT_EQ(e->station, t.station);
    // The station's front normal is the tag's outward normal.
    bool found = false;
    for (const auto& s : sim.world().params().stations) {
      if (s.name == t.station) {
        found = true;
        EXPECT_NEAR(AngleDiff(e->yaw, s.front_yaw), 0.0, 1e-9);
      }
    }
    EXPECT_TRUE(found);
  }
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
