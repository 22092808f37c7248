// SPDX-License-Identifier: Apache-2.0
// Discovery metrics on hand-made sequences whose answers are known by construction.
#include "obscura/eval/discovery_score.h"

#include <gtest/gtest.h>

#include "obscura/core/error.h"

namespace obscura::eval {
namespace {

/// A scripted sequence: per frame, the truth's presence, the per-frame matching and the labels present.
struct Script {
  std::vector<int> frames;
  std::vector<std::vector<LabelPair>> matches;
  std::vector<std::set<int>> present;
  PresenceByFrame presence;

  void Frame(int f, std::map<int, ObjectPresence> objects, std::vector<LabelPair> m, std::set<int> labels) {
    frames.push_back(f);
    presence[f] = std::move(objects);
    matches.push_back(std::move(m));
    present.push_back(std::move(labels));
  }
  DiscoveryScore Score() const { return ScoreDiscovery(frames, matches, present, presence); }
};

constexpr ObjectPresence kPartly{true, false};
constexpr ObjectPresence kInside{true, true};

TEST(DiscoveryScore, PersonLabelledThreeFramesAfterEnteringHasLatencyThree) {
  Script s;
  s.Frame(0, {}, {}, {});
  s.Frame(1, {{1, kPartly}}, {}, {});
  s.Frame(2, {{1, kInside}}, {}, {});
  s.Frame(3, {{1, kInside}}, {}, {});
  s.Frame(4, {{1, kInside}}, {}, {});
  for (int f = 5; f < 9; ++f) s.Frame(f, {{1, kInside}}, {{7, 1}}, {7});
  const DiscoveryScore d = s.Score();
  ASSERT_EQ(d.objects.size(), 1u);
  ASSERT_EQ(d.objects[0].episodes.size(), 1u);
  const EntryEpisode& e = d.objects[0].episodes[0];
  EXPECT_EQ(e.first_frame, 1);
  EXPECT_EQ(e.last_frame, 8);
  EXPECT_EQ(e.entered_frame, 2);
  EXPECT_EQ(e.labelled_frame, 5);
  EXPECT_EQ(e.latency_frames, 3);
  EXPECT_EQ(e.labels, std::vector<int>{7});
  EXPECT_EQ(d.max_latency_frames, 3);
  EXPECT_EQ(d.episodes_entered, 1);
  EXPECT_EQ(d.episodes_never_labelled, 0);
  EXPECT_FALSE(d.objects[0].keeps_label.has_value());
  EXPECT_TRUE(d.spurious.empty());
}

TEST(DiscoveryScore, LabelBeforeWhollyEnteringCountsAsZeroLatency) {
  Script s;
  s.Frame(0, {{1, kPartly}}, {{2, 1}}, {2});
  s.Frame(1, {{1, kPartly}}, {{2, 1}}, {2});
  s.Frame(2, {{1, kInside}}, {{2, 1}}, {2});
  const DiscoveryScore d = s.Score();
  EXPECT_EQ(d.objects[0].episodes[0].latency_frames, 0);
}

TEST(DiscoveryScore, BoundingBoxFlickerAtTheBoundaryStaysOneEpisode) {
  Script s;  // in_volume flickers (an arm crosses the boundary), partly_in_volume does not
  s.Frame(10, {{1, kPartly}}, {}, {});
  s.Frame(11, {{1, kInside}}, {}, {});
  s.Frame(12, {{1, kPartly}}, {{3, 1}}, {3});
  s.Frame(13, {{1, kInside}}, {{3, 1}}, {3});
  const DiscoveryScore d = s.Score();
  ASSERT_EQ(d.objects[0].episodes.size(), 1u);
  EXPECT_EQ(d.objects[0].episodes[0].entered_frame, 11);
  EXPECT_EQ(d.objects[0].episodes[0].latency_frames, 1);
}

TEST(DiscoveryScore, PersonWhoLeavesAndReturnsWithItsLabelKeepsIt) {
  Script s;
  s.Frame(0, {{1, kInside}}, {{4, 1}}, {4});
  s.Frame(1, {{1, kInside}}, {{4, 1}}, {4});
  s.Frame(2, {}, {}, {});  // left the volume entirely
  s.Frame(3, {}, {}, {});
  s.Frame(4, {{1, kInside}}, {}, {});
  s.Frame(5, {{1, kInside}}, {{4, 1}}, {4});
  const DiscoveryScore d = s.Score();
  ASSERT_EQ(d.objects[0].episodes.size(), 2u);
  EXPECT_EQ(d.objects[0].episodes[1].latency_frames, 1);
  ASSERT_TRUE(d.objects[0].keeps_label.has_value());
  EXPECT_TRUE(*d.objects[0].keeps_label);
  EXPECT_EQ(d.objects_losing_label, 0);
}

TEST(DiscoveryScore, PersonWhoReturnsUnderANewLabelLosesIt) {
  Script s;
  s.Frame(0, {{1, kInside}}, {{4, 1}}, {4});
  s.Frame(1, {}, {}, {});
  s.Frame(2, {{1, kInside}}, {{5, 1}}, {5});
  const DiscoveryScore d = s.Score();
  ASSERT_TRUE(d.objects[0].keeps_label.has_value());
  EXPECT_FALSE(*d.objects[0].keeps_label);
  EXPECT_EQ(d.objects_losing_label, 1);
}

TEST(DiscoveryScore, TwoLabelsOnOnePersonAreCountedAndTheSecondIsSpurious) {
  Script s;
  // Label 2 tracks the person; label 9 appears on the same person for frames 1-4 (unmatched:
  // the per-frame matching is one-to-one), disappears, and comes back for one frame at 7.
  s.Frame(0, {{1, kInside}}, {{2, 1}}, {2});
  for (int f = 1; f <= 4; ++f) s.Frame(f, {{1, kInside}}, {{2, 1}}, {2, 9});
  s.Frame(5, {{1, kInside}}, {{9, 1}}, {9});  // 9 takes over for a frame
  s.Frame(6, {{1, kInside}}, {{2, 1}}, {2});
  s.Frame(7, {{1, kInside}}, {{2, 1}}, {2, 9});
  const DiscoveryScore d = s.Score();
  EXPECT_EQ(d.objects[0].episodes[0].labels, (std::vector<int>{2, 9}));
  EXPECT_EQ(d.episodes_with_several_labels, 1);
  ASSERT_EQ(d.spurious.size(), 1u);
  EXPECT_EQ(d.spurious[0].label, 9);
  EXPECT_EQ(d.spurious[0].frames_spurious, 5);
  EXPECT_EQ(d.spurious[0].longest_run_frames, 4);
  EXPECT_EQ(d.spurious[0].longest_run_first_frame, 1);
  EXPECT_EQ(d.max_spurious_run_frames, 4);
}

TEST(DiscoveryScore, GhostLabelOnNoObjectIsSpuriousAndUnlabelledEntryIsCounted) {
  Script s;
  s.Frame(0, {{1, kInside}}, {}, {6});
  s.Frame(1, {{1, kInside}}, {}, {6});
  s.Frame(2, {{1, kInside}}, {}, {});
  const DiscoveryScore d = s.Score();
  EXPECT_EQ(d.episodes_entered, 1);
  EXPECT_EQ(d.episodes_never_labelled, 1);
  EXPECT_FALSE(d.max_latency_frames.has_value());
  ASSERT_EQ(d.spurious.size(), 1u);
  EXPECT_EQ(d.spurious[0].longest_run_frames, 2);
}

TEST(DiscoveryScore, MismatchedInputLengthsAreAUsageError) {
  EXPECT_THROW(ScoreDiscovery({0, 1}, {{}}, {{}, {}}, {}), UsageError);
  EXPECT_THROW(ScoreDiscovery({1, 0}, {{}, {}}, {{}, {}}, {}), UsageError);
}

}  // namespace
}  // namespace obscura::eval
