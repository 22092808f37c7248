// SPDX-License-Identifier: Apache-2.0
/// @file module_layers.h
/// @brief The layering checks of module_layers_test.cc, as functions of a source tree root so
///        that the test can also run them on a small broken tree and see them fail.
///
/// A module m is include/obscura/m/ + src/m/ (+ src/m/CMakeLists.txt). Its rank is its place in
/// kModuleOrder. Checked:
///  - each `#include "obscura/x/..."` of a header or source of m names m itself, or a module x of
///    lower rank that m's CMakeLists.txt links (obscura_x);
///  - m's CMakeLists.txt links no module of higher rank;
///  - pipeline/ holds no plotting code: no plot_* file, no include of a report plot header, no
///    PlotImage / PlotCanvas / Render...Plot.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace obscura::testing {

/// Lowest first. A module may include and link only modules before it (docs/architecture.md).
inline const std::vector<std::string> kModuleOrder = {"core",  "appearance", "volume", "occluder",
                                                      "multiobject", "synth", "eval", "calibration", "report",
                                                      "pipeline"};

/// The modules src/CMakeLists.txt adds, in its order.
std::vector<std::string> ModulesInBuild(const std::filesystem::path& root);
/// The modules m's src/m/CMakeLists.txt links (tokens obscura_<x> and Obscura::<x>), other than m.
std::vector<std::string> LinkedModules(const std::filesystem::path& root, const std::string& module);
/// One line per include or link that breaks the layering, "file:line: message"; empty if none.
std::vector<std::string> LayerViolations(const std::filesystem::path& root,
                                         const std::vector<std::string>& order);
/// One line per piece of plotting code under include/obscura/pipeline and src/pipeline.
std::vector<std::string> PlotCodeInPipeline(const std::filesystem::path& root);

}  // namespace obscura::testing
