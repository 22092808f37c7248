// SPDX-License-Identifier: Apache-2.0
/// @file module_layers_test.cc
/// @brief No header or source of a lower module includes one of a higher module (order:
///        core < appearance < volume < occluder < multiobject < synth < eval < calibration < report <
///        pipeline), each include is backed by a declared link, and pipeline/ holds no plotting
///        code. The checker is shown to fail on a small tree that breaks each rule.
#include <gtest/gtest.h>

#include <fstream>

#include "architecture/module_layers.h"
#include "common/temp_dir.h"

namespace obscura::testing {
namespace {
namespace fs = std::filesystem;

std::string Joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(ModuleLayers, EveryModuleOfTheBuildHasAPlaceInTheOrder) {
  const std::vector<std::string> built = ModulesInBuild(OBSCURA_SOURCE_DIR);
  ASSERT_FALSE(built.empty()) << "no foreach(module ...) in src/CMakeLists.txt";
  for (const std::string& m : built)
    EXPECT_NE(std::find(kModuleOrder.begin(), kModuleOrder.end(), m), kModuleOrder.end()) << m;
  // The build adds the modules lowest first, in the documented order.
  std::vector<std::string> ordered;
  for (const std::string& m : kModuleOrder)
    if (std::find(built.begin(), built.end(), m) != built.end()) ordered.push_back(m);
  EXPECT_EQ(built, ordered);
}

TEST(ModuleLayers, TheReportModuleIsBelowThePipeline) {
  const std::vector<std::string> pipeline = LinkedModules(OBSCURA_SOURCE_DIR, "pipeline");
  EXPECT_NE(std::find(pipeline.begin(), pipeline.end(), "report"), pipeline.end());
  const std::vector<std::string> report = LinkedModules(OBSCURA_SOURCE_DIR, "report");
  EXPECT_EQ(std::find(report.begin(), report.end(), "pipeline"), report.end());
}

TEST(ModuleLayers, NoModuleIncludesAHigherOne) {
  const std::vector<std::string> v = LayerViolations(OBSCURA_SOURCE_DIR, kModuleOrder);
  EXPECT_TRUE(v.empty()) << Joined(v);
}

TEST(ModuleLayers, PipelineHoldsNoPlottingCode) {
  const std::vector<std::string> v = PlotCodeInPipeline(OBSCURA_SOURCE_DIR);
  EXPECT_TRUE(v.empty()) << Joined(v);
}

TEST(ModuleLayers, ABrokenTreeIsReportedRuleByRule) {
  // A two-module tree: report below pipeline. report.h includes the pipeline (an arrow back up),
  // and pipeline/ has a plot file and a plot include.
  TempDir dir("obscura_module_layers_");
  const fs::path root = dir.path();
  Write(root / "src/CMakeLists.txt", "foreach(module core report pipeline)\nendforeach()\n");
  Write(root / "src/core/CMakeLists.txt", "obscura_add_library(core SOURCES a.cc)\n");
  Write(root / "src/report/CMakeLists.txt", "obscura_add_library(report DEPS PUBLIC obscura_core)\n");
  Write(root / "src/pipeline/CMakeLists.txt", "obscura_add_library(pipeline DEPS PUBLIC obscura_report)\n");
  Write(root / "include/obscura/report/report.h", "#pragma once\n#include \"obscura/pipeline/reconstruct.h\"\n");
  Write(root / "src/pipeline/checkpoint.h", "#pragma once\n#include \"obscura/report/plot_tracks.h\"\n");
  Write(root / "src/pipeline/plot_canvas.cc", "int x;\n");
  Write(root / "src/pipeline/run.cc", "#include \"obscura/core/scene.h\"\n");
  const std::vector<std::string> order = {"core", "report", "pipeline"};

  const std::string layers = Joined(LayerViolations(root, order));
  EXPECT_NE(layers.find("include/obscura/report/report.h:2: report includes pipeline/reconstruct.h"),
            std::string::npos)
      << layers;
  // pipeline includes core without linking it.
  EXPECT_NE(layers.find("src/pipeline/run.cc:1: pipeline includes core/scene.h but"), std::string::npos) << layers;
  const std::string plots = Joined(PlotCodeInPipeline(root));
  EXPECT_NE(plots.find("src/pipeline/checkpoint.h:2: plotting code"), std::string::npos) << plots;
  EXPECT_NE(plots.find("src/pipeline/plot_canvas.cc: a plot file"), std::string::npos) << plots;

  // A module linking one above it, and one missing from the order.
  Write(root / "src/report/CMakeLists.txt", "obscura_add_library(report DEPS PUBLIC obscura_core obscura_pipeline)\n");
  const std::string links = Joined(LayerViolations(root, {"core", "pipeline", "report"}));
  EXPECT_NE(links.find("src/pipeline/CMakeLists.txt: pipeline links report"), std::string::npos) << links;
  EXPECT_NE(Joined(LayerViolations(root, {"core", "report"})).find("module 'pipeline' has no place"),
            std::string::npos);
}

}  // namespace
}  // namespace obscura::testing
