#include "tag_amcl/filter/localization_state.h"

namespace tag_amcl {

std::string ToString(LocalizationState state) {
  switch (state) {
    case LocalizationState::kUninitialized: return "UNINITIALIZED";
    case LocalizationState::kGlobal: return "GLOBAL";
    case LocalizationState::kConverging: return "CONVERGING";
    case LocalizationState::kTracking: return "TRACKING";
    case LocalizationState::kKidnapped: return "KIDNAPPED";
  }
  return "UNKNOWN";
}

}  // namespace tag_amcl
