#pragma once
// The localizer's state as published on ~status.

#include <cstdint>
#include <string>

namespace tag_amcl {

enum class LocalizationState : uint8_t {
  kUninitialized = 0,  // no pose yet: waiting for initialpose, a tag seed or global localization
  kGlobal = 1,         // particles spread over the map (global localization)
  kConverging = 2,     // a pose was given or found; the set is still wide
  kTracking = 3,       // the set is tight around one pose
  kKidnapped = 4,      // the estimate is believed wrong (kidnap monitor)
};

std::string ToString(LocalizationState state);

}  // namespace tag_amcl
