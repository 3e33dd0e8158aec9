// Tests include/tag_amcl/ros/param_reader.h: YamlParamReader on temporary
// files (the RosParamReader needs a master and is covered by rostests).
#include "tag_amcl/ros/param_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "testing/temp_dir.h"

namespace tag_amcl {
namespace {

using testing::TempDir;

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

class YamlParamReaderTest : public ::testing::Test {
 protected:
  std::string write(const std::string& content) { return dir_.writeText("params.yaml", content); }
  TempDir dir_;
};

TEST_F(YamlParamReaderTest, ReadsEachType) {
  YamlParamReader r(write("a_double: 1.5\nan_int: 42\nint_for_double: 7\na_bool: true\nno: false\n"
                          "a_string: hello\nnumber_as_string: 12\n"));
  double d = 0;
  int i = 0;
  bool b = false;
  std::string s;
  EXPECT_TRUE(r.get("a_double", &d));
  EXPECT_DOUBLE_EQ(d, 1.5);
  EXPECT_TRUE(r.get("an_int", &i));
  EXPECT_EQ(i, 42);
  EXPECT_TRUE(r.get("int_for_double", &d));
  EXPECT_DOUBLE_EQ(d, 7.0);
  EXPECT_TRUE(r.get("a_bool", &b));
  EXPECT_TRUE(b);
  EXPECT_TRUE(r.get("no", &b));
  EXPECT_FALSE(b);
  EXPECT_TRUE(r.get("a_string", &s));
  EXPECT_EQ(s, "hello");
  EXPECT_TRUE(r.get("number_as_string", &s));
  EXPECT_EQ(s, "12");
  EXPECT_TRUE(r.errors().empty());
  EXPECT_TRUE(r.unusedKeys().empty());
}

TEST_F(YamlParamReaderTest, MissingKeyLeavesTheDefault) {
  YamlParamReader r(write("a: 1\n"));
  double d = 3.25;
  EXPECT_FALSE(r.has("b"));
  EXPECT_FALSE(r.get("b", &d));
  EXPECT_DOUBLE_EQ(d, 3.25);
  EXPECT_TRUE(r.errors().empty());
}

TEST_F(YamlParamReaderTest, WrongTypeIsRecordedAsAnErrorNamingKeyAndFile) {
  const std::string path = write("max_particles: many\nmin_particles: 12.5\nflag: maybe\nname: [1, 2]\nrate: abc\n");
  YamlParamReader r(path);
  int i = 7;
  bool b = false;
  std::string s = "keep";
  double d = 1.0;
  EXPECT_FALSE(r.get("max_particles", &i));
  EXPECT_FALSE(r.get("min_particles", &i));
  EXPECT_EQ(i, 7);
  EXPECT_FALSE(r.get("flag", &b));
  EXPECT_FALSE(r.get("name", &s));
  EXPECT_EQ(s, "keep");
  EXPECT_FALSE(r.get("rate", &d));
  EXPECT_DOUBLE_EQ(d, 1.0);
  const auto& errors = r.errors();
  ASSERT_EQ(errors.size(), 5u);
  EXPECT_NE(errors[0].find("'max_particles'"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("an integer"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find(path), std::string::npos) << errors[0];
  EXPECT_NE(errors[2].find("true or false"), std::string::npos) << errors[2];
  EXPECT_NE(errors[3].find("a string"), std::string::npos) << errors[3];
  EXPECT_NE(errors[4].find("a number"), std::string::npos) << errors[4];
}

TEST_F(YamlParamReaderTest, UnusedKeysAreReported) {
  YamlParamReader r(write("laser_max_beams: 30\nlaser_max_beam: 60\nodom_alpha1: 0.2\n"));
  int beams = 0;
  double a = 0;
  r.get("laser_max_beams", &beams);
  r.get("odom_alpha1", &a);
  r.get("never_there", &a);
  const auto unused = r.unusedKeys();
  ASSERT_EQ(unused.size(), 1u);
  EXPECT_EQ(unused[0], "laser_max_beam");
}

TEST_F(YamlParamReaderTest, HasDoesNotCountAsUse) {
  YamlParamReader r(write("initial_pose_x: 1.0\n"));
  EXPECT_TRUE(r.has("initial_pose_x"));
  EXPECT_TRUE(Contains(r.unusedKeys(), "initial_pose_x"));
}

TEST_F(YamlParamReaderTest, SetOverridesAndAdds) {
  YamlParamReader r(write("max_particles: 100\n"));
  r.set("max_particles", "250");
  r.set("random_seed", "9");
  int n = 0, seed = 0;
  EXPECT_TRUE(r.get("max_particles", &n));
  EXPECT_EQ(n, 250);
  EXPECT_TRUE(r.get("random_seed", &seed));
  EXPECT_EQ(seed, 9);
  EXPECT_TRUE(r.errors().empty());
}

TEST_F(YamlParamReaderTest, ErrorsInOverridesNameTheOptionNotTheFile) {
  YamlParamReader r(write("max_particles: 100\nmin_particles: many\n"));
  r.set("max_particles", "abc", "--set max_particles=abc");
  int n = 0;
  EXPECT_FALSE(r.get("max_particles", &n));
  EXPECT_FALSE(r.get("min_particles", &n));
  ASSERT_EQ(r.errors().size(), 2u);
  EXPECT_EQ(r.errors()[0], "--set max_particles=abc: 'max_particles' must be an integer");
  EXPECT_NE(r.errors()[1].find("params.yaml: 'min_particles'"), std::string::npos) << r.errors()[1];
  EXPECT_FALSE(r.fileIsEmpty());
}

TEST_F(YamlParamReaderTest, EmptyFileHasNoKeys) {
  YamlParamReader r(write(""));
  EXPECT_TRUE(r.fileIsEmpty());
  EXPECT_TRUE(r.unusedKeys().empty());
  double d = 0;
  EXPECT_FALSE(r.get("x", &d));
  EXPECT_NE(r.sourceName().find("params.yaml"), std::string::npos);
  r.set("map_file", "m.yaml");
  EXPECT_TRUE(r.fileIsEmpty());  // overrides are not the file's
  EXPECT_TRUE(YamlParamReader(write("# only a comment\n")).fileIsEmpty());
}

TEST_F(YamlParamReaderTest, MissingFileThrows) {
  try {
    YamlParamReader r(dir_.file("absent.yaml"));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.yaml"), std::string::npos) << e.what();
  }
}

TEST_F(YamlParamReaderTest, BrokenYamlThrows) {
  const std::string path = write("min_particles: [100\nmax_particles: {\n");
  try {
    YamlParamReader r(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not valid YAML"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(YamlParamReaderTest, TopLevelListThrows) {
  EXPECT_THROW(YamlParamReader(write("- a\n- b\n")), std::runtime_error);
  EXPECT_THROW(YamlParamReader(write("just a scalar\n")), std::runtime_error);
}

// param_reader.h: "both programs read a parameter file identically". A file
// loaded with `rosparam load` gives `selective_resampling: 1` and
// `max_particles: 5000.0` to the node, which RosParamReader accepts (int for
// bool, integral double for int). The same file must load offline.
TEST_F(YamlParamReaderTest, AcceptsTheSpellingsTheRosReaderAccepts) {
  YamlParamReader r(write("selective_resampling: 1\ntf_broadcast: 0\nmax_particles: 5000.0\n"));
  bool selective = false, broadcast = true;
  int max_particles = 0;
  EXPECT_TRUE(r.get("selective_resampling", &selective));
  EXPECT_TRUE(selective);
  EXPECT_TRUE(r.get("tf_broadcast", &broadcast));
  EXPECT_FALSE(broadcast);
  EXPECT_TRUE(r.get("max_particles", &max_particles));
  EXPECT_EQ(max_particles, 5000);
  EXPECT_TRUE(r.errors().empty()) << r.errors().front();
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
