// SPDX-License-Identifier: Apache-2.0
/// @file eval_cli_test.cc
/// @brief `obscura eval` as a user runs it: text, --json, --csv, and exit 3 naming a missing file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/run_obscura.h"
#include "eval/eval_dataset.h"

namespace obscura::testing {
namespace {

void WriteShiftedBoxScene(EvalDataset& ds) {
  for (int f = 0; f < ds.frames(); ++f) {
    auto truth = EmptyGrid("label");
    SetBox(*truth, Box(0, 0, 5, 9, 3, 8), 1.0f);
    ds.WriteTruth(f, truth);
    auto result = EmptyGrid("label");
    SetBox(*result, Box(1, 0, 5, 10, 3, 8), 2.0f);
    ds.WriteResult(f, result);
  }
  ds.WriteEmptyOccluders();
}

TEST(EvalCli, JsonSummaryAndPerFrameCsv) {
  EvalDataset ds(2);
  WriteShiftedBoxScene(ds);
  TempDir out;
  const RunResult r =
      RunObscura({"eval", ds.dataset().string(), ds.result().string(), "--json", "--csv", (out / "frames.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["foreground_iou"].get<double>(), 9.0 / 11.0, 1e-12);
  EXPECT_NEAR(j["object_iou"].get<double>(), 9.0 / 11.0, 1e-12);
  EXPECT_EQ(j["id_switches"].get<int>(), 0);
  EXPECT_TRUE(j["occluder"]["raw"].contains("precision"));
  const std::string csv = ReadText(out / "frames.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "frame,foreground_iou,label_precision,true_m3,predicted_m3,unknown_m3,ghost_m3,id_switches,iou_1,"
            "track_error_mm_1");
  EXPECT_NE(csv.find("\n1,0.818182,0.9,"), std::string::npos) << csv;
}

TEST(EvalCli, TextSummaryByDefault) {
  EvalDataset ds(1);
  WriteShiftedBoxScene(ds);
  const RunResult r = RunObscura({"eval", (ds.dataset() / "scene.yaml").string(), ds.result().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("foreground_iou      0.8182"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("object 1 <- label 2"), std::string::npos) << r.out;
}

TEST(EvalCli, MissingResultFrameExitsWithBadInputNamingTheFile) {
  EvalDataset ds(2);
  WriteShiftedBoxScene(ds);
  std::filesystem::remove(ds.result() / "frames/000001/dynamic.vdb");
  const RunResult r = RunObscura({"eval", ds.dataset().string(), ds.result().string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("frames/000001/dynamic.vdb"), std::string::npos) << r.err;
}

TEST(EvalCli, BadFramesOptionIsAUsageError) {
  EvalDataset ds(1);
  WriteShiftedBoxScene(ds);
  const RunResult r = RunObscura({"eval", ds.dataset().string(), ds.result().string(), "--frames", "3"});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace obscura::testing
