#pragma once
// main() of a unit-test binary. catkin_add_gtest links gtest but not
// gtest_main, and every test/unit/**/*_test.cpp is its own binary, so each
// test file includes this header exactly once, after its tests.

#include <gtest/gtest.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Death tests fork: re-execute the binary rather than fork a threaded process.
  ::testing::GTEST_FLAG(death_test_style) = "threadsafe";
  return RUN_ALL_TESTS();
}
