// Replays every committed fuzz corpus (test/fuzz/corpus/<harness>/*, the
// seeds and each input a fuzzer once crashed on) through its harness, linked
// here without libFuzzer (TAG_AMCL_FUZZ_REPLAY). Part of `make test` (the
// catkin build's fuzz_corpus_test) and of tools/fuzz_all.sh --replay (the
// ASan/UBSan build's fuzz_corpus_test); a few seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz_support.h"

namespace tag_amcl {
namespace fuzz {
namespace {

const std::vector<std::string> kHarnesses = {
    "fuzz_bag",          "fuzz_camera_calibration", "fuzz_camera_info",  "fuzz_compressed_image",
    "fuzz_feature_map",  "fuzz_image",              "fuzz_laser_scan",   "fuzz_map_yaml",
    "fuzz_offline_params", "fuzz_scenario",         "fuzz_tag_map"};

TEST(FuzzCorpus, EveryHarnessIsLinkedAndHasACorpus) {
  std::vector<std::string> linked;
  for (const auto& target : Targets()) linked.push_back(target.first);
  std::sort(linked.begin(), linked.end());
  EXPECT_EQ(linked, kHarnesses);
  for (const std::string& name : kHarnesses) {
    EXPECT_TRUE(std::filesystem::is_directory(RepoPath("test/fuzz/corpus/" + name))) << name;
  }
}

class CorpusReplay : public ::testing::TestWithParam<std::string> {};

TEST_P(CorpusReplay, EveryInputRunsThrough) {
  FuzzEntry entry = nullptr;
  for (const auto& target : Targets()) {
    if (target.first == GetParam()) entry = target.second;
  }
  ASSERT_NE(entry, nullptr);
  std::vector<std::filesystem::path> files;
  for (const auto& f : std::filesystem::directory_iterator(RepoPath("test/fuzz/corpus/" + GetParam()))) {
    if (f.is_regular_file()) files.push_back(f.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    std::ifstream in(path, std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(entry(bytes.data(), bytes.size()), 0);
  }
  RecordProperty("inputs", static_cast<int>(files.size()));
  std::string stages;
  for (const auto& [stage, count] : TakeReached()) stages += " " + stage + "=" + std::to_string(count);
  std::printf("%s: %zu inputs, reached%s\n", GetParam().c_str(), files.size(), stages.c_str());
}

INSTANTIATE_TEST_SUITE_P(Harnesses, CorpusReplay, ::testing::ValuesIn(kHarnesses),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace fuzz
}  // namespace tag_amcl

#include "testing/gtest_main.h"
