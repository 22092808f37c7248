// SPDX-License-Identifier: Apache-2.0
/// @file tracks_csv_test.cc
/// @brief tracks.csv text follows shared/spec/outputs.md and is written whole.
#include "obscura/multiobject/tracks_csv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace obscura::multiobject {
namespace {

TEST(TracksCsv, HeaderAndRowsFollowTheOutputContract) {
  const std::vector<TrackRecord> rows = {{3, 1, 0.5, -0.25, 0.9, 0.12, "new"},
                                         {4, 1, 0.55, -0.2, 0.91, 0.13, "tracked"},
                                         {5, 1, 0.55, -0.2, 0.91, 0.0, "lost"}};
  const std::string text = FormatTracksCsv(rows);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "frame,label,x,y,z,volume_m3,state");
  std::getline(in, line);
  EXPECT_EQ(line, "3,1,0.5000,-0.2500,0.9000,0.12000,new");
  int count = 1;
  while (std::getline(in, line)) ++count;
  EXPECT_EQ(count, 3);
  const auto dir = std::filesystem::temp_directory_path() / ("obscura_tracks_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  WriteTracksCsv(dir / "tracks.csv", rows);
  std::ifstream f(dir / "tracks.csv");
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(ss.str(), text);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace obscura::multiobject
