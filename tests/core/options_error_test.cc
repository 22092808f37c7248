// SPDX-License-Identifier: Apache-2.0
/// @file options_error_test.cc
/// @brief A failed options check is one exception type, OptionsError (a UsageError: exit 2),
///        with the caller's name and the check's reason in its message.
#include <gtest/gtest.h>

#include "obscura/core/options_error.h"

namespace obscura {
namespace {

struct StrideOptions {
  int stride = 1;
  bool Check(std::string* error) const {
    if (stride >= 1) return true;
    *error = "stride must be >= 1, got " + std::to_string(stride);
    return false;
  }
};

TEST(OptionsError, AFailedCheckThrowsItWithCallerAndReason) {
  StrideOptions bad;
  bad.stride = 0;
  try {
    CheckOptions(bad, "sampler options");
    FAIL() << "no exception";
  } catch (const OptionsError& e) {
    EXPECT_STREQ(e.what(), "sampler options: stride must be >= 1, got 0");
  }
  EXPECT_NO_THROW(CheckOptions(StrideOptions{}, "sampler options"));
}

TEST(OptionsError, IsAUsageErrorSoTheCliExitsWith2) {
  StrideOptions bad;
  bad.stride = -3;
  EXPECT_THROW(CheckOptions(bad, "x"), UsageError);
  EXPECT_EQ(kExitUsage, 2);
}

}  // namespace
}  // namespace obscura
