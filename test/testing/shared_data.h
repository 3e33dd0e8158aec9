#pragma once
// Locates the shared, read-only test data (../shared/data next to the project
// root, see /work/shared/data/README.md). Tests that need a file skip with a
// message naming it when it is missing:
//
//   const std::string yaml = SharedDataFile("maps/willow-full-0.05.yaml");
//   TAG_AMCL_SKIP_IF_MISSING(yaml);

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace tag_amcl {
namespace testing {

inline std::string SharedDataDir() { return std::string(TAG_AMCL_SOURCE_DIR) + "/../shared/data"; }

inline std::string SharedDataFile(const std::string& relative) {
  return SharedDataDir() + "/" + relative;
}

inline bool FileReadable(const std::string& path) { return static_cast<bool>(std::ifstream(path)); }

}  // namespace testing
}  // namespace tag_amcl

#define TAG_AMCL_SKIP_IF_MISSING(path)                                                          \
  do {                                                                                          \
    if (!::tag_amcl::testing::FileReadable(path)) {                                             \
      GTEST_SKIP() << "shared test data missing: " << (path)                                    \
                   << " (expected under ../shared/data relative to the project root; see the " \
                      "data README)";                                                           \
    }                                                                                           \
  } while (0)
