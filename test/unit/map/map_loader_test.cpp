// Tests include/tag_amcl/map/map_loader.h: map_server's YAML + image format.
// Every file is written into a fresh temporary directory at test time.
#include "tag_amcl/map/map_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "testing/pose_matchers.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;
using testing::TempDir;

// A 3 x 2 image, row 0 on top:
//   0 (black)   255 (white)  128 (mid grey)
//   255         0            200
const std::vector<uint8_t> kPixels = {0, 255, 128, 255, 0, 200};

std::string Yaml(const std::string& image, const std::string& extra = "",
                 const std::string& resolution = "0.1") {
  return "image: " + image + "\nresolution: " + resolution +
         "\norigin: [1.0, -2.0, 0.5]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra;
}

class MapLoaderTest : public ::testing::Test {
 protected:
  // Writes map.pgm (kPixels) and map.yaml with `yaml`; returns the YAML path.
  std::string write(const std::string& yaml) {
    dir_.writePgm("map.pgm", 3, 2, kPixels);
    return dir_.writeText("map.yaml", yaml);
  }
  // Expects LoadMapFromYaml to throw a MapLoadError whose message contains
  // every one of `needles`.
  void expectError(const std::string& yaml_path, const std::vector<std::string>& needles) {
    try {
      LoadMapFromYaml(yaml_path);
      ADD_FAILURE() << "no MapLoadError for " << yaml_path;
    } catch (const MapLoadError& e) {
      const std::string what = e.what();
      for (const auto& needle : needles) {
        EXPECT_NE(what.find(needle), std::string::npos) << "'" << needle << "' not in: " << what;
      }
      EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type: " << e.what();
    }
  }
  TempDir dir_;
};

TEST_F(MapLoaderTest, TrinaryDefaultThresholdsAndRowFlip) {
  const OccupancyMap map = LoadMapFromYaml(write(Yaml("map.pgm")));
  ASSERT_EQ(map.width(), 3);
  ASSERT_EQ(map.height(), 2);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.1);
  EXPECT_TRUE(PoseNear(map.origin(), Pose2(1.0, -2.0, 0.5), 1e-12));
  // Image row 0 (top) is grid row j = 1.
  EXPECT_EQ(+map.value(0, 1), 100);  // black: occ 1.0 > 0.65
  EXPECT_EQ(+map.value(1, 1), 0);    // white: occ 0.0 < 0.196
  EXPECT_EQ(+map.value(2, 1), -1);   // 128: occ 0.498, between the thresholds
  EXPECT_EQ(+map.value(0, 0), 0);
  EXPECT_EQ(+map.value(1, 0), 100);
  EXPECT_EQ(+map.value(2, 0), -1);   // 200: occ 0.216 >= 0.196
}

TEST_F(MapLoaderTest, ScaleModeKeepsGradedValues) {
  const OccupancyMap map = LoadMapFromYaml(write(Yaml("map.pgm", "mode: scale\n")));
  EXPECT_EQ(+map.value(0, 1), 100);
  EXPECT_EQ(+map.value(1, 1), 0);
  // map_server: 1 + 98 * (occ - free) / (occupied - free), truncated.
  // 128: occ = 127/255 = 0.49804 -> 66.198 -> 66. 200: occ = 55/255 -> 5.249 -> 5.
  EXPECT_EQ(+map.value(2, 1), 66);
  EXPECT_EQ(+map.value(2, 0), 5);
}

TEST_F(MapLoaderTest, RawModeCopiesPixelsClampedTo100) {
  dir_.writePgm("raw.pgm", 3, 2, {0, 50, 100, 101, 255, 7});
  const OccupancyMap map = LoadMapFromYaml(dir_.writeText("raw.yaml", Yaml("raw.pgm", "mode: raw\n")));
  EXPECT_EQ(+map.value(0, 1), 0);
  EXPECT_EQ(+map.value(1, 1), 50);
  EXPECT_EQ(+map.value(2, 1), 100);
  EXPECT_EQ(+map.value(0, 0), 100);
  EXPECT_EQ(+map.value(1, 0), 100);
  EXPECT_EQ(+map.value(2, 0), 7);
}

TEST_F(MapLoaderTest, NegateSwapsDarkAndLight) {
  std::string yaml = Yaml("map.pgm");
  yaml.replace(yaml.find("negate: 0"), 9, "negate: 1");
  const OccupancyMap map = LoadMapFromYaml(write(yaml));
  EXPECT_EQ(+map.value(0, 1), 0);    // black is free when negated
  EXPECT_EQ(+map.value(1, 1), 100);  // white is occupied
  EXPECT_EQ(+map.value(2, 1), -1);   // 128: occ 0.502, still unknown
  EXPECT_EQ(+map.value(2, 0), 100);  // 200: occ 0.784 > 0.65
}

TEST_F(MapLoaderTest, NegateAcceptsBooleans) {
  std::string yaml = Yaml("map.pgm");
  yaml.replace(yaml.find("negate: 0"), 9, "negate: true");
  EXPECT_EQ(LoadMapFromYaml(write(yaml)).value(0, 1), 0);
}

TEST_F(MapLoaderTest, CustomThresholds) {
  // Pixel 20: occ 0.922; pixel 40: occ 0.843; pixel 230: occ 0.098; pixel 210: occ 0.176.
  dir_.writePgm("t.pgm", 4, 1, {20, 40, 230, 210});
  const auto load = [&](const std::string& occupied, const std::string& free) {
    return LoadMapFromYaml(dir_.writeText(
        "t.yaml", "image: t.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: " +
                      occupied + "\nfree_thresh: " + free + "\n"));
  };
  const OccupancyMap strict = load("0.9", "0.1");
  EXPECT_EQ(+strict.value(0, 0), 100);
  EXPECT_EQ(+strict.value(1, 0), -1);
  EXPECT_EQ(+strict.value(2, 0), 0);
  EXPECT_EQ(+strict.value(3, 0), -1);
  const OccupancyMap loose = load("0.65", "0.196");
  EXPECT_EQ(+loose.value(1, 0), 100);
  EXPECT_EQ(+loose.value(3, 0), 0);
}

TEST_F(MapLoaderTest, PngGrayAndColour) {
  cv::Mat gray(2, 3, CV_8UC1);
  for (int k = 0; k < 6; ++k) gray.at<uint8_t>(k / 3, k % 3) = kPixels[k];
  ASSERT_TRUE(cv::imwrite(dir_.file("gray.png"), gray));
  const OccupancyMap from_gray = LoadMapFromYaml(dir_.writeText("gray.yaml", Yaml("gray.png")));
  EXPECT_EQ(+from_gray.value(0, 1), 100);
  EXPECT_EQ(+from_gray.value(1, 1), 0);
  EXPECT_EQ(+from_gray.value(1, 0), 100);

  cv::Mat colour(2, 3, CV_8UC3);
  for (int k = 0; k < 6; ++k) {
    const uint8_t v = kPixels[k];
    colour.at<cv::Vec3b>(k / 3, k % 3) = cv::Vec3b(v, v, v);
  }
  ASSERT_TRUE(cv::imwrite(dir_.file("colour.png"), colour));
  const OccupancyMap from_colour = LoadMapFromYaml(dir_.writeText("colour.yaml", Yaml("colour.png")));
  EXPECT_EQ(from_colour.cells(), from_gray.cells());
}

TEST_F(MapLoaderTest, TransparentPixelsAreUnknownInScaleMode) {
  cv::Mat rgba(1, 2, CV_8UC4);
  rgba.at<cv::Vec4b>(0, 0) = cv::Vec4b(255, 255, 255, 255);  // opaque white: free
  rgba.at<cv::Vec4b>(0, 1) = cv::Vec4b(128, 128, 128, 0);    // transparent grey
  ASSERT_TRUE(cv::imwrite(dir_.file("alpha.png"), rgba));
  const OccupancyMap map =
      LoadMapFromYaml(dir_.writeText("alpha.yaml", Yaml("alpha.png", "mode: scale\n")));
  EXPECT_EQ(+map.value(0, 0), 0);
  EXPECT_EQ(+map.value(1, 0), -1);
}

// map_server (image_loader.cpp) applies negate before the mode switch, so a
// raw map with negate: 1 stores 255 - pixel.
TEST_F(MapLoaderTest, RawModeHonoursNegateAsMapServer) {
  dir_.writePgm("raw.pgm", 3, 1, {255, 200, 0});
  std::string yaml = Yaml("raw.pgm", "mode: raw\n");
  yaml.replace(yaml.find("negate: 0"), 9, "negate: 1");
  const OccupancyMap map = LoadMapFromYaml(dir_.writeText("raw.yaml", yaml));
  EXPECT_EQ(+map.value(0, 0), 0);    // 255 - 255
  EXPECT_EQ(+map.value(1, 0), 55);   // 255 - 200
  EXPECT_EQ(+map.value(2, 0), 100);  // 255 - 0, clamped
}

// map_server: transparency only turns the *in-between* band unknown, and only
// a fully transparent pixel (alpha < 1.0 on a 0..255 value) counts; walls
// and free space keep their class whatever their alpha.
TEST_F(MapLoaderTest, TransparencyOnlyAffectsTheUnknownBandAsMapServer) {
  cv::Mat rgba(1, 3, CV_8UC4);
  rgba.at<cv::Vec4b>(0, 0) = cv::Vec4b(0, 0, 0, 0);          // transparent black
  rgba.at<cv::Vec4b>(0, 1) = cv::Vec4b(255, 255, 255, 0);    // transparent white
  rgba.at<cv::Vec4b>(0, 2) = cv::Vec4b(128, 128, 128, 128);  // half-transparent grey
  ASSERT_TRUE(cv::imwrite(dir_.file("alpha.png"), rgba));
  const OccupancyMap map = LoadMapFromYaml(dir_.writeText("alpha.yaml", Yaml("alpha.png", "mode: scale\n")));
  EXPECT_EQ(+map.value(0, 0), 100);
  EXPECT_EQ(+map.value(1, 0), 0);
  EXPECT_EQ(+map.value(2, 0), 66);  // graded as an opaque pixel
}

TEST_F(MapLoaderTest, ImagePathIsRelativeToTheYamlNotTheWorkingDirectory) {
  const std::string yaml = write(Yaml("map.pgm"));
  char cwd[4096];
  ASSERT_NE(getcwd(cwd, sizeof(cwd)), nullptr);
  ASSERT_EQ(chdir("/"), 0);
  OccupancyMap map;
  EXPECT_NO_THROW(map = LoadMapFromYaml(yaml));
  ASSERT_EQ(chdir(cwd), 0);
  EXPECT_EQ(map.width(), 3);
}

TEST_F(MapLoaderTest, AbsoluteImagePath) {
  dir_.writePgm("abs.pgm", 3, 2, kPixels);
  const OccupancyMap map =
      LoadMapFromYaml(dir_.writeText("abs.yaml", Yaml(dir_.file("abs.pgm"))));
  EXPECT_EQ(+map.value(0, 1), 100);
}

TEST_F(MapLoaderTest, MetadataDefaultsAndFields) {
  const MapMetadata meta = LoadMapMetadata(write(Yaml("map.pgm")));
  EXPECT_EQ(meta.image, "map.pgm");
  EXPECT_DOUBLE_EQ(meta.resolution, 0.1);
  EXPECT_FALSE(meta.negate);
  EXPECT_DOUBLE_EQ(meta.occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(meta.free_thresh, 0.196);
  EXPECT_EQ(meta.mode, "trinary");
}

TEST(MapFromImage, UsesTheStride) {
  // Two rows of 2 pixels stored with a stride of 4 (2 bytes of padding).
  const unsigned char pixels[] = {0, 255, 77, 77, 255, 0, 77, 77};
  MapMetadata meta;
  meta.resolution = 0.5;
  const OccupancyMap map = MapFromImage(pixels, 2, 2, 4, meta);
  EXPECT_EQ(+map.value(0, 1), 100);
  EXPECT_EQ(+map.value(1, 1), 0);
  EXPECT_EQ(+map.value(0, 0), 0);
  EXPECT_EQ(+map.value(1, 0), 100);
}

// --- One clear error per kind of bad input --------------------------------

TEST_F(MapLoaderTest, MissingYamlFile) {
  expectError(dir_.file("nope.yaml"), {"nope.yaml", "does not exist"});
}

TEST_F(MapLoaderTest, MissingImage) {
  expectError(dir_.writeText("m.yaml", Yaml("ghost.pgm")), {"m.yaml", "ghost.pgm", "does not exist"});
}

TEST_F(MapLoaderTest, ImageThatIsNotAnImage) {
  dir_.writeText("junk.pgm", "this is not a picture");
  expectError(dir_.writeText("m.yaml", Yaml("junk.pgm")), {"junk.pgm", "not a readable image"});
}

TEST_F(MapLoaderTest, BrokenYaml) {
  expectError(dir_.writeText("m.yaml", "image: map.pgm\nresolution: [0.1\norigin: {"),
              {"m.yaml", "not valid YAML"});
}

TEST_F(MapLoaderTest, TopLevelNotAMapping) {
  expectError(dir_.writeText("m.yaml", "- 1\n- 2\n"), {"m.yaml", "mapping"});
}

TEST_F(MapLoaderTest, MissingImageField) {
  expectError(dir_.writeText("m.yaml", "resolution: 0.1\norigin: [0, 0, 0]\n"), {"'image'"});
}

TEST_F(MapLoaderTest, MissingResolution) {
  expectError(write("image: map.pgm\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"),
              {"map.yaml", "missing field 'resolution'"});
}

TEST_F(MapLoaderTest, NegativeResolution) {
  expectError(write(Yaml("map.pgm", "", "-0.05")), {"map.yaml", "'resolution'", "> 0"});
}

TEST_F(MapLoaderTest, ZeroResolution) {
  expectError(write(Yaml("map.pgm", "", "0")), {"'resolution'", "> 0"});
}

TEST_F(MapLoaderTest, NonNumericResolution) {
  expectError(write(Yaml("map.pgm", "", "fine")), {"'resolution'", "number"});
}

TEST_F(MapLoaderTest, OriginNotAThreeList) {
  const std::string rest = "image: map.pgm\nresolution: 0.1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  expectError(write(rest + "origin: [1.0, 2.0]\n"), {"'origin'", "[x, y, yaw]"});
  expectError(write(rest + "origin: 3.0\n"), {"'origin'", "[x, y, yaw]"});
  expectError(write(rest + "origin: [1.0, a, 0]\n"), {"'origin'", "numbers"});
  expectError(write(rest), {"missing field 'origin'"});
}

TEST_F(MapLoaderTest, FreeThreshAboveOccupiedThresh) {
  expectError(write("image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.3\n"
                    "free_thresh: 0.6\n"),
              {"free_thresh", "occupied_thresh", "<="});
}

TEST_F(MapLoaderTest, ThresholdOutsideUnitInterval) {
  expectError(write("image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 1.5\n"
                    "free_thresh: 0.1\n"),
              {"'occupied_thresh'", "[0, 1]"});
}

TEST_F(MapLoaderTest, UnknownMode) {
  expectError(write(Yaml("map.pgm", "mode: fancy\n")), {"'mode'", "fancy", "trinary"});
}

// Issue 14: values map_server would refuse, and sizes that cannot be loaded.
TEST_F(MapLoaderTest, ResolutionOutsideWhatAMapCanHave) {
  expectError(write(Yaml("map.pgm", "", "1e-9")), {"map.yaml", "'resolution'", "1e-09", "[0.001, 10]"});
  expectError(write(Yaml("map.pgm", "", "50")), {"'resolution'", "[0.001, 10]"});
  EXPECT_NO_THROW(LoadMapFromYaml(write(Yaml("map.pgm", "", "0.001"))));
}

TEST_F(MapLoaderTest, NegateMustBeAFlag) {
  for (const std::string bad : {"'yes'", "\"1\"", "2", "-1", "[0]", "maybe"}) {
    std::string yaml = Yaml("map.pgm");
    yaml.replace(yaml.find("negate: 0"), 9, "negate: " + bad);
    expectError(write(yaml), {"map.yaml", "'negate'", "0 or 1"});
  }
}

TEST_F(MapLoaderTest, HugeImageIsRefusedFromItsHeaderNamingTheFile) {
  // Headers claiming 100000 x 100000 pixels with almost no data: refused
  // before decoding allocates 10 GB (OpenCV would only say "assertion failed").
  dir_.writeText("huge.pgm", "P5\n# a comment\n100000 100000\n255\n" + std::string(64, '\x7f'));
  expectError(dir_.writeText("m.yaml", Yaml("huge.pgm")), {"m.yaml", "huge.pgm", "100000x100000 cells"});
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\x01\x86\xa0\0\x01\x86\xa0\x08\0\0\0\0", 33);
  dir_.writeText("huge.png", png);
  expectError(dir_.writeText("p.yaml", Yaml("huge.png")), {"p.yaml", "huge.png", "100000x100000 cells"});
  // A PGM whose header is fine but whose pixels are missing.
  dir_.writeText("short.pgm", "P5\n300 200\n255\n" + std::string(10, '\x7f'));
  expectError(dir_.writeText("s.yaml", Yaml("short.pgm")), {"s.yaml", "short.pgm"});
}

// --- Real maps (shared data) ------------------------------------------------

TEST(MapLoaderRealMaps, IntelBenchmarkMap) {
  const std::string yaml = testing::SharedDataFile("benchmark2d/intel/map.yaml");
  TAG_AMCL_SKIP_IF_MISSING(yaml);
  const OccupancyMap map = LoadMapFromYaml(yaml);
  EXPECT_EQ(map.width(), 830);
  EXPECT_EQ(map.height(), 793);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.05);
  EXPECT_TRUE(PoseNear(map.origin(), Pose2(-20.9, -25.85, 0.0), 1e-9));
  EXPECT_GT(map.countFree(), 10000);
  int occupied = 0;
  for (int j = 0; j < map.height(); ++j)
    for (int i = 0; i < map.width(); ++i) occupied += map.isOccupied(i, j);
  EXPECT_GT(occupied, 1000);
}

TEST(MapLoaderRealMaps, WillowGarageMap) {
  const std::string yaml = testing::SharedDataFile("maps/willow-full-0.05.yaml");
  TAG_AMCL_SKIP_IF_MISSING(yaml);
  const OccupancyMap map = LoadMapFromYaml(yaml);
  EXPECT_EQ(map.width(), 1165);
  EXPECT_EQ(map.height(), 945);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.05);
  EXPECT_GT(map.countFree(), 100000);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
