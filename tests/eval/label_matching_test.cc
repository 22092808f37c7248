// SPDX-License-Identifier: Apache-2.0
/// @file label_matching_test.cc
/// @brief Hungarian assignment against brute force over all assignments; id-switch scenarios.
#include "obscura/eval/label_matching.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

namespace obscura::eval {
namespace {

/// Best total overlap over all one-to-one partial assignments (exhaustive search).
std::int64_t BruteForceBest(const std::vector<std::vector<std::int64_t>>& overlap) {
  const int rows = static_cast<int>(overlap.size());
  const int cols = rows ? static_cast<int>(overlap[0].size()) : 0;
  std::vector<bool> used(cols, false);
  std::function<std::int64_t(int)> best = [&](int r) -> std::int64_t {
    if (r == rows) return 0;
    std::int64_t b = best(r + 1);  // row r unmatched
    for (int c = 0; c < cols; ++c) {
      if (used[c]) continue;
      used[c] = true;
      b = std::max(b, overlap[r][c] + best(r + 1));
      used[c] = false;
    }
    return b;
  };
  return best(0);
}

TEST(MaxOverlapAssignment, MatchesBruteForceOnRandomRectangularMatrices) {
  std::mt19937 rng(0);
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 6), cols = 1 + static_cast<int>(rng() % 6);
    std::vector<std::vector<std::int64_t>> overlap(rows, std::vector<std::int64_t>(cols));
    for (auto& row : overlap)
      for (auto& o : row) o = (rng() % 3 == 0) ? 0 : static_cast<std::int64_t>(rng() % 100);
    const LabelAssignment a = MaxOverlapAssignment(overlap);
    ASSERT_EQ(a.total_overlap, BruteForceBest(overlap)) << "trial " << trial;
    // One-to-one, consistent both ways, no zero-overlap pair, and the total adds up.
    std::int64_t total = 0;
    for (int r = 0; r < rows; ++r) {
      const int c = a.column_of_row[r];
      if (c < 0) continue;
      EXPECT_EQ(a.row_of_column[c], r);
      EXPECT_GT(overlap[r][c], 0);
      total += overlap[r][c];
    }
    EXPECT_EQ(total, a.total_overlap);
  }
}

TEST(MaxOverlapAssignment, PrefersTheGlobalOptimumOverTheGreedyChoice) {
  // Greedy takes (0,0)=10 and then (1,1)=1: total 11. The optimum is (0,1)+(1,0) = 9 + 8 = 17.
  const LabelAssignment a = MaxOverlapAssignment({{10, 9}, {8, 1}});
  EXPECT_EQ(a.total_overlap, 17);
  EXPECT_EQ(a.column_of_row[0], 1);
  EXPECT_EQ(a.column_of_row[1], 0);
}

TEST(MaxOverlapAssignment, LabelWithoutOverlapStaysUnmatched) {
  const LabelAssignment a = MaxOverlapAssignment({{5, 0}, {0, 0}, {0, 3}});
  EXPECT_EQ(a.column_of_row[0], 0);
  EXPECT_EQ(a.column_of_row[1], -1);
  EXPECT_EQ(a.column_of_row[2], 1);
}

TEST(MaxOverlapAssignment, EmptyMatrix) {
  const LabelAssignment a = MaxOverlapAssignment({});
  EXPECT_TRUE(a.column_of_row.empty());
  EXPECT_EQ(a.total_overlap, 0);
}

TEST(CountIdSwitches, StableMatchingHasNone) {
  const std::vector<std::vector<LabelPair>> m(5, {{7, 1}, {8, 2}});
  EXPECT_EQ(CountIdSwitches(m).total, 0);
}

TEST(CountIdSwitches, SwapOfTwoLabelsCountsOncePerObject) {
  std::vector<std::vector<LabelPair>> m = {{{7, 1}, {8, 2}}, {{7, 1}, {8, 2}}, {{7, 2}, {8, 1}}, {{7, 2}, {8, 1}}};
  const IdSwitchCount c = CountIdSwitches(m);
  EXPECT_EQ(c.total, 2);
  EXPECT_EQ(c.per_frame, (std::vector<int>{0, 0, 2, 0}));
}

TEST(CountIdSwitches, NewLabelOnAKnownObjectIsOneSwitch) {
  const IdSwitchCount c = CountIdSwitches({{{7, 1}}, {{9, 1}}});
  EXPECT_EQ(c.total, 1);
}

TEST(CountIdSwitches, LabelJumpingToANewObjectIsOneSwitch) {
  // Object 1 leaves; label 7 is then put on object 2, which was never seen before.
  const IdSwitchCount c = CountIdSwitches({{{7, 1}}, {}, {{7, 2}}});
  EXPECT_EQ(c.total, 1);
  EXPECT_EQ(c.per_frame[2], 1);
}

TEST(CountIdSwitches, GapsDoNotCountOrReset) {
  // Object 1 is missed for two frames and found again by the same label: no switch.
  EXPECT_EQ(CountIdSwitches({{{7, 1}}, {}, {}, {{7, 1}}}).total, 0);
}

}  // namespace
}  // namespace obscura::eval
