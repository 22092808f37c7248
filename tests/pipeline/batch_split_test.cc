// SPDX-License-Identifier: Apache-2.0
/// @file batch_split_test.cc
/// @brief The frame split of `mpirun obscura batch` (RankFrames): for every range and rank count,
///        the chunks are contiguous, in rank order, cover the range exactly once and differ in
///        size by at most one (checked against the range itself, frame by frame).
#include <gtest/gtest.h>

#include <algorithm>

#include "obscura/pipeline/batch_distributed.h"

namespace obscura {
namespace {

TEST(BatchSplit, ChunksCoverEveryFrameOnceInRankOrderWithSizesWithinOne) {
  for (int first : {0, 7})
    for (int count = 1; count <= 20; ++count)
      for (int ranks = 1; ranks <= 25; ++ranks) {
        const FrameRange all{first, first + count - 1};
        int next = all.first, smallest = count, largest = 0;
        for (int r = 0; r < ranks; ++r) {
          const FrameRange c = RankFrames(all, r, ranks);
          if (c.Count() == 0) continue;
          ASSERT_EQ(c.first, next) << count << " frames, " << ranks << " ranks, rank " << r;
          next = c.last + 1;
          smallest = std::min(smallest, c.Count());
          largest = std::max(largest, c.Count());
        }
        EXPECT_EQ(next, all.last + 1) << count << " frames, " << ranks << " ranks: every frame once";
        if (ranks <= count) EXPECT_LE(largest - smallest, 1) << count << " frames, " << ranks << " ranks";
        else EXPECT_EQ(largest, 1) << "more ranks than frames: one frame each, the rest idle";
      }
}

}  // namespace
}  // namespace obscura
