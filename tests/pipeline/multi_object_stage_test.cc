// SPDX-License-Identifier: Apache-2.0
// Placeholder (helper MOS replaces it this session).
#include <gtest/gtest.h>

#include "obscura/pipeline/multi_object_stage.h"

TEST(MultiObjectStageOptions, DefaultsAreValid) {
  obscura::MultiObjectStageOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error)) << error;
}
