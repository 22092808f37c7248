// SPDX-License-Identifier: Apache-2.0
/// @file module_layers.cc
/// @brief Include and link scan of the module layering (see module_layers.h).
#include "architecture/module_layers.h"

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace obscura::testing {
namespace fs = std::filesystem;
namespace {

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Every regular file of dir (recursively), sorted; none if dir does not exist.
std::vector<fs::path> FilesUnder(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool IsSource(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".h" || ext == ".hpp" || ext == ".cc" || ext == ".cpp";
}

/// The headers and sources of module m.
std::vector<fs::path> ModuleSources(const fs::path& root, const std::string& m) {
  std::vector<fs::path> out;
  for (const fs::path& dir : {root / "include" / "obscura" / m, root / "src" / m})
    for (const fs::path& p : FilesUnder(dir))
      if (IsSource(p)) out.push_back(p);
  return out;
}

int Rank(const std::vector<std::string>& order, const std::string& m) {
  const auto it = std::find(order.begin(), order.end(), m);
  return it == order.end() ? -1 : static_cast<int>(it - order.begin());
}

std::string Where(const fs::path& root, const fs::path& p, int line) {
  return fs::relative(p, root).string() + ":" + std::to_string(line);
}

}  // namespace

std::vector<std::string> ModulesInBuild(const fs::path& root) {
  const std::string text = ReadText(root / "src" / "CMakeLists.txt");
  std::smatch m;
  std::vector<std::string> out;
  if (!std::regex_search(text, m, std::regex(R"(foreach\s*\(\s*module\s+([^)]*)\))"))) return out;
  std::istringstream names(m[1].str());
  for (std::string n; names >> n;) out.push_back(n);
  return out;
}

std::vector<std::string> LinkedModules(const fs::path& root, const std::string& module) {
  const std::string text = ReadText(root / "src" / module / "CMakeLists.txt");
  std::set<std::string> found;
  const std::regex link(R"((?:obscura_|Obscura::)([a-z]+))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it)
    if ((*it)[1].str() != module) found.insert((*it)[1].str());
  // obscura_add_library / obscura_add_test are functions, not modules.
  found.erase("add");
  return {found.begin(), found.end()};
}

std::vector<std::string> LayerViolations(const fs::path& root, const std::vector<std::string>& order) {
  std::vector<std::string> out;
  for (const std::string& m : ModulesInBuild(root)) {
    const int rank = Rank(order, m);
    if (rank < 0) {
      out.push_back("src/CMakeLists.txt: module '" + m + "' has no place in the module order");
      continue;
    }
    const std::vector<std::string> linked = LinkedModules(root, m);
    for (const std::string& dep : linked)
      if (Rank(order, dep) >= rank)
        out.push_back("src/" + m + "/CMakeLists.txt: " + m + " links " + dep + ", which is not below it");
    const std::regex include(R"(^\s*#\s*include\s*[<"]obscura/([a-z_]+)/([^">]+)[">])");
    for (const fs::path& p : ModuleSources(root, m)) {
      std::istringstream lines(ReadText(p));
      int n = 0;
      for (std::string line; std::getline(lines, line);) {
        ++n;
        std::smatch inc;
        if (!std::regex_search(line, inc, include)) continue;
        const std::string x = inc[1].str();
        if (x == m) continue;
        const std::string what = m + " includes " + x + "/" + inc[2].str();
        if (Rank(order, x) < 0 || Rank(order, x) >= rank)
          out.push_back(Where(root, p, n) + ": " + what + " (" + x + " is not below " + m + ")");
        else if (std::find(linked.begin(), linked.end(), x) == linked.end())
          out.push_back(Where(root, p, n) + ": " + what + " but src/" + m + "/CMakeLists.txt does not link obscura_" + x);
      }
    }
  }
  return out;
}

std::vector<std::string> PlotCodeInPipeline(const fs::path& root) {
  std::vector<std::string> out;
  const std::regex plot_use(R"(#\s*include\s*"obscura/report/plot_|\bPlotImage\b|\bPlotCanvas\b|\bRender[A-Za-z]*Plot\b)");
  for (const fs::path& dir : {root / "include" / "obscura" / "pipeline", root / "src" / "pipeline"})
    for (const fs::path& p : FilesUnder(dir)) {
      if (p.filename().string().rfind("plot_", 0) == 0)
        out.push_back(fs::relative(p, root).string() + ": a plot file in pipeline/ (its place is report/)");
      if (!IsSource(p)) continue;
      std::istringstream lines(ReadText(p));
      int n = 0;
      for (std::string line; std::getline(lines, line);)
        if (++n, std::regex_search(line, plot_use))
          out.push_back(Where(root, p, n) + ": plotting code in pipeline/: " + line);
    }
  return out;
}

}  // namespace obscura::testing
