// SPDX-License-Identifier: Apache-2.0
/// @file tracks_csv_test.cc
/// @brief tracks.csv text follows shared/spec/outputs.md and is written whole.
#include "obscura/multiobject/tracks_csv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/temp_dir.h"
#include "obscura/core/error.h"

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
  const testing::TempDir dir("obscura_tracks_");
  WriteTracksCsv(dir / "tracks.csv", rows);
  std::ifstream f(dir / "tracks.csv");
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(ss.str(), text);
}

TEST(TracksCsv, ReadingAWrittenFileReproducesItsText) {
  const std::vector<TrackRecord> rows = {{3, 1, 0.5, -0.25, 0.9, 0.12, "new"}, {4, 2, -1.2345, 2.5, 0.0, 0.0, "lost"}};
  const testing::TempDir dir("obscura_tracks_");
  WriteTracksCsv(dir / "tracks.csv", rows);
  const std::vector<TrackRecord> read = ReadTracksCsv(dir / "tracks.csv");
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[1].label, 2);
  EXPECT_EQ(read[1].state, "lost");
  EXPECT_EQ(FormatTracksCsv(read), FormatTracksCsv(rows));
}

TEST(TracksCsv, MalformedRowIsAnInputErrorNamingFileAndLine) {
  const testing::TempDir dir("obscura_tracks_");
  std::ofstream(dir / "tracks.csv") << "frame,label,x,y,z,volume_m3,state\n3,1,0.5,x,0.9,0.1,new\n";
  try {
    ReadTracksCsv(dir / "tracks.csv");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tracks.csv: line 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadTracksCsv(dir / "missing.csv"), InputError);
}

}  // namespace
}  // namespace obscura::multiobject
