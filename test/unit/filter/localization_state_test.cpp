// Tests include/tag_amcl/filter/localization_state.h.
#include "tag_amcl/filter/localization_state.h"

#include <gtest/gtest.h>
#include <tag_amcl/LocalizationStatus.h>

namespace tag_amcl {
namespace {

TEST(LocalizationState, NamesAsPublishedOnStatus) {
  EXPECT_EQ(ToString(LocalizationState::kUninitialized), "UNINITIALIZED");
  EXPECT_EQ(ToString(LocalizationState::kGlobal), "GLOBAL");
  EXPECT_EQ(ToString(LocalizationState::kConverging), "CONVERGING");
  EXPECT_EQ(ToString(LocalizationState::kTracking), "TRACKING");
  EXPECT_EQ(ToString(LocalizationState::kKidnapped), "KIDNAPPED");
  EXPECT_EQ(ToString(static_cast<LocalizationState>(99)), "UNKNOWN");
}

TEST(LocalizationState, ValuesMatchTheStatusMessageConstants) {
  // The numeric value goes into tag_amcl/LocalizationStatus.state.
  using Msg = tag_amcl::LocalizationStatus;
  EXPECT_EQ(static_cast<int>(LocalizationState::kUninitialized), static_cast<int>(Msg::UNINITIALIZED));
  EXPECT_EQ(static_cast<int>(LocalizationState::kGlobal), static_cast<int>(Msg::GLOBAL));
  EXPECT_EQ(static_cast<int>(LocalizationState::kConverging), static_cast<int>(Msg::CONVERGING));
  EXPECT_EQ(static_cast<int>(LocalizationState::kTracking), static_cast<int>(Msg::TRACKING));
  EXPECT_EQ(static_cast<int>(LocalizationState::kKidnapped), static_cast<int>(Msg::KIDNAPPED));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
