#pragma once
// Checks of a parameter validation's messages: exactly these, or, table
// driven, each case changing default parameters and naming a part of the
// message the validation must return.

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace tag_amcl {
namespace testing {

// Whether one of `errors` contains `text`.
inline bool HasErrorNaming(const std::vector<std::string>& errors, const std::string& text) {
  for (const auto& e : errors)
    if (e.find(text) != std::string::npos) return true;
  return false;
}

// `errors` are exactly `expected`, in this order.
inline void ExpectErrorsAre(const std::vector<std::string>& errors, const std::vector<std::string>& expected) {
  ASSERT_EQ(errors.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(errors[k], expected[k]);
}

template <class Params>
struct ValidationCase {
  const char* text;  // a part of the message it must produce
  void (*mutate)(Params*);
};

// For each case, validate(Params() changed by case.mutate) must return a
// message containing case.text (with exactly_one: that message alone).
template <class Params, class Validate>
void ExpectEveryCaseReported(const std::vector<ValidationCase<Params>>& cases, Validate validate,
                             bool exactly_one = false) {
  for (const ValidationCase<Params>& c : cases) {
    Params p;
    c.mutate(&p);
    const std::vector<std::string> errors = validate(p);
    EXPECT_FALSE(errors.empty()) << c.text;
    EXPECT_TRUE(HasErrorNaming(errors, c.text)) << c.text << (errors.empty() ? ": no error" : ": " + errors[0]);
    if (exactly_one) EXPECT_EQ(errors.size(), 1u) << c.text;
  }
}

}  // namespace testing
}  // namespace tag_amcl
