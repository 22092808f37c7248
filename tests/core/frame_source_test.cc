// SPDX-License-Identifier: Apache-2.0
/// @file frame_source_test.cc
/// @brief Frame patterns and reading frames of a generated dataset, including a frame missing
/// later in the range and images whose size disagrees with the calibration.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "core/test_dataset.h"
#include "obscura/core/error.h"
#include "obscura/core/frame_source.h"
#include "obscura/core/scene.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;

TEST(ExpandFramePattern, ReplacesCameraAndPaddedOrPlainFrame) {
  EXPECT_EQ(ExpandFramePattern("frames/{camera}/{frame:06d}.png", "cam3", 42), "frames/cam3/000042.png");
  EXPECT_EQ(ExpandFramePattern("{camera}_{frame:4d}.jpg", "c", 7), "c_0007.jpg");
  EXPECT_EQ(ExpandFramePattern("{frame}.png", "c", 1234567), "1234567.png");
  EXPECT_EQ(ExpandFramePattern("{frame:d}.png", "c", 5), "5.png");
  EXPECT_EQ(ExpandFramePattern("{frame:03d}.png", "c", 12345), "12345.png") << "padding never truncates";
  EXPECT_EQ(ExpandFramePattern("{camera}/{camera}.mp4", "left", 9), "left/left.mp4");
}

TEST(ExpandFramePattern, UnknownPlaceholderOrUnmatchedBraceIsAnInputError) {
  EXPECT_THROW(ExpandFramePattern("{cam}/{frame}.png", "c", 0), InputError);
  EXPECT_THROW(ExpandFramePattern("{frame:x}.png", "c", 0), InputError);
  EXPECT_THROW(ExpandFramePattern("{frame.png", "c", 0), InputError);
  try {
    ExpandFramePattern("a/{view}.png", "c", 0);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("{view}"), std::string::npos) << e.what();
  }
}

TEST(IsImagePattern, FramePlaceholderMeansImagesOtherwiseVideo) {
  EXPECT_TRUE(IsImagePattern("frames/{camera}/{frame:06d}.png"));
  EXPECT_TRUE(IsImagePattern("{frame}.jpg"));
  EXPECT_FALSE(IsImagePattern("frames/{camera}.mp4"));
}

TEST(FrameSource, ReadsEveryFrameAndCountsConsecutiveImages) {
  TempDir dir;
  const Scene scene = LoadScene(testing::WriteTinyDataset(dir.path()));
  FrameSource frames(scene, scene.frames, "frames", FrameSource::Kind::kColor);
  EXPECT_FALSE(frames.IsVideo());
  EXPECT_EQ(frames.CountAvailable(1), 3);
  EXPECT_EQ(frames.PathOf(2, 1), (dir.path() / "frames/cam2/000001.png").lexically_normal());
  for (int f = 0; f < 3; ++f) {
    const cv::Mat img = frames.Read(0, f);
    EXPECT_EQ(img.type(), CV_8UC3);
    EXPECT_EQ(img.cols, 32);
    EXPECT_EQ(img.rows, 24);
  }
  FrameSource as_mask(scene, scene.frames, "masks", FrameSource::Kind::kMask);
  EXPECT_EQ(as_mask.Read(0, 0).type(), CV_8UC1);
}

TEST(FrameSource, FrameMissingLaterInTheRangeNamesTheFileAndFrame) {
  TempDir dir;
  const Scene scene = LoadScene(testing::WriteTinyDataset(dir.path()));
  fs::remove(dir / "frames/cam1/000002.png");  // after LoadScene: only frame 0 is checked there
  FrameSource frames(scene, scene.frames, "frames", FrameSource::Kind::kColor);
  EXPECT_NO_THROW(frames.Read(1, 1));
  try {
    frames.Read(1, 2);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("frames/cam1/000002.png"), std::string::npos) << msg;
    EXPECT_NE(msg.find("camera 'cam1'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("frame 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
  }
}

TEST(FrameSource, UnreadableOrWronglySizedFrameIsAnInputError) {
  TempDir dir;
  const Scene scene = LoadScene(testing::WriteTinyDataset(dir.path()));
  testing::WriteText(dir / "frames/cam0/000001.png", "this is not a PNG");
  cv::imwrite((dir / "frames/cam0/000002.png").string(), cv::Mat(10, 20, CV_8UC3, cv::Scalar(1, 2, 3)));
  FrameSource frames(scene, scene.frames, "frames", FrameSource::Kind::kColor);
  try {
    frames.Read(0, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("000001.png: unreadable image"), std::string::npos) << e.what();
  }
  try {
    frames.Read(0, 2);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("image is 20x10 but the calibration says 32x24"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace obscura
