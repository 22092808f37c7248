// SPDX-License-Identifier: Apache-2.0
/// @file config_defaults_test.cc
/// @brief Every config/*.yaml spells out the defaults of the options structs it names, key by key:
///        each YAML section equals the struct's options tree (VisitOptions; core/options_tree.h),
///        no key missing, none unknown, every value the struct's default. A deliberately broken
///        copy shows that the comparison names the mismatched key. And `reconstruct --config`'s
///        reader: the file gives the defaults back, an option set in a file is set, a typo is an
///        InputError naming file and key.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "common/temp_dir.h"
#include "obscura/appearance/options_fields.h"
#include "obscura/core/error.h"
#include "obscura/eval/options_fields.h"
#include "obscura/multiobject/options_fields.h"
#include "obscura/occluder/options_fields.h"
#include "obscura/pipeline/options_fields.h"
#include "obscura/volume/options_fields.h"

namespace obscura {
namespace {
namespace fs = std::filesystem;

const fs::path kConfigDir = fs::path(OBSCURA_SOURCE_DIR) / "config";

/// One section of a config file and the defaults it must equal.
struct Section {
  std::vector<std::string> path;  // keys from the file's root; empty: the whole file
  nlohmann::json defaults;
};

/// What each config/*.yaml documents. scene.defaults.yaml is tested by tests/core/scene_test.cc
/// (it is a scene, loaded by LoadScene).
std::map<std::string, std::vector<Section>> ConfigFiles() {
  return {
      {"reconstruct.yaml", {{{}, OptionsTree(ReconstructOptions{})}}},
      {"appearance.yaml",
       {{{"appearance", "store"}, OptionsTree(AppearanceStoreOptions{})},
        {{"appearance", "evidence"}, OptionsTree(ForegroundEvidenceOptions{})}}},
      {"volume.yaml",
       {{{"volume", "hull"}, OptionsTree(HullOptions{})}, {{"volume", "mesh"}, OptionsTree(MeshExportOptions{})}}},
      {"occluder.yaml",
       {{{"occluder", "map"}, OptionsTree(OccluderMapOptions{})},
        {{"occluder", "integrator"}, OptionsTree(OccluderIntegratorOptions{})},
        {{"occluder", "thresholds"}, OptionsTree(OccluderThresholds{})},
        {{"occluder", "prior"}, OptionsTree(OcclusionPriorOptions{})}}},
      {"multiobject.yaml", {{{"multiobject"}, OptionsTree(multiobject::MultiObjectOptions{})}}},
      {"eval.yaml", {{{}, OptionsTree(eval::EvalOptions{})}}},
      {"scene.defaults.yaml", {}},
  };
}

/// Differences between a config file and the defaults it documents: per section TreeDifferences
/// (dotted keys from the file's root), plus keys of the file that no section covers.
std::vector<std::string> ConfigDifferences(const fs::path& file, const std::vector<Section>& sections) {
  const nlohmann::json tree = LoadYamlTree(file);
  std::vector<std::string> out;
  nlohmann::json rest = tree;  // what no section covers
  for (const Section& s : sections) {
    const nlohmann::json* node = &tree;
    std::string prefix;
    for (const std::string& k : s.path) {
      prefix += k + ".";
      if (!node->is_object() || !node->contains(k)) {
        out.push_back(prefix.substr(0, prefix.size() - 1) + " (missing)");
        node = nullptr;
        break;
      }
      node = &node->at(k);
    }
    if (!node) continue;
    for (std::string& d : TreeDifferences(s.defaults, *node, prefix)) out.push_back(std::move(d));
    // Remove the covered section from `rest`, and parents left empty by it.
    if (s.path.empty()) {
      rest = nlohmann::json::object();
      continue;
    }
    std::vector<nlohmann::json*> chain = {&rest};
    for (size_t i = 0; i + 1 < s.path.size() && chain.back()->contains(s.path[i]); ++i)
      chain.push_back(&chain.back()->at(s.path[i]));
    if (chain.size() == s.path.size()) chain.back()->erase(s.path.back());
    for (size_t i = chain.size() - 1; i > 0; --i)
      if (chain[i]->empty()) chain[i - 1]->erase(s.path[i - 1]);
  }
  for (auto it = rest.begin(); it != rest.end(); ++it) out.push_back(it.key() + " (no options struct documents it)");
  return out;
}

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ConfigDefaults, EveryConfigFileIsChecked) {
  const auto files = ConfigFiles();
  for (const auto& e : fs::directory_iterator(kConfigDir))
    if (e.path().extension() == ".yaml")
      EXPECT_TRUE(files.count(e.path().filename().string())) << e.path() << " is not compared with any struct";
}

TEST(ConfigDefaults, EachFileEqualsItsStructsKeyByKey) {
  for (const auto& [name, sections] : ConfigFiles()) {
    if (sections.empty()) continue;
    const std::vector<std::string> d = ConfigDifferences(kConfigDir / name, sections);
    EXPECT_TRUE(d.empty()) << "config/" << name << " differs from the structs' defaults at:\n" << Joined(d);
  }
}

/// config/<name> with the line holding `key: <value>` (first match after `after`) rewritten to
/// `key: value`, written to dir; the replacement must happen.
fs::path BrokenCopy(const std::string& name, const std::string& after, const std::string& key,
                    const std::string& value, const fs::path& dir) {
  std::string text = ReadText(kConfigDir / name);
  const size_t from = text.find(after);
  EXPECT_NE(from, std::string::npos) << after;
  const std::regex line("(\\n\\s*" + key + ":\\s*)[^\\s#]+");
  std::smatch m;
  const std::string tail = text.substr(from);
  EXPECT_TRUE(std::regex_search(tail, m, line)) << key;
  text = text.substr(0, from) + m.prefix().str() + m[1].str() + value + m.suffix().str();
  const fs::path out = dir / name;
  std::ofstream(out) << text;
  return out;
}

TEST(ConfigDefaults, ABrokenCopyNamesTheMismatchedKey) {
  testing::TempDir dir("obscura_config_defaults_");
  // sample_stride drifted from 4 (the struct) to 2 (the file) once: the comparison must say so.
  const fs::path stride = BrokenCopy("reconstruct.yaml", "compensation:", "sample_stride", "2", dir.path());
  const std::vector<std::string> d = ConfigDifferences(stride, ConfigFiles().at("reconstruct.yaml"));
  ASSERT_EQ(d.size(), 1u) << Joined(d);
  EXPECT_EQ(d[0].rfind("evidence.compensation.sample_stride (2, default 4)", 0), 0u) << d[0];

  // A module file, deep in a section.
  const fs::path model = BrokenCopy("occluder.yaml", "model:", "p_false_alarm", "0.07", dir.path());
  const std::vector<std::string> dm = ConfigDifferences(model, ConfigFiles().at("occluder.yaml"));
  ASSERT_EQ(dm.size(), 1u) << Joined(dm);
  EXPECT_EQ(dm[0].rfind("occluder.map.model.p_false_alarm (0.07", 0), 0u) << dm[0];

  // A renamed key: the struct's key is missing and the file's is unknown.
  const std::string text = std::regex_replace(ReadText(kConfigDir / "volume.yaml"), std::regex("\\bp_min_stored:"),
                                              "p_minimum_stored:");
  std::ofstream(dir / "volume.yaml") << text;
  const std::string dv = Joined(ConfigDifferences(dir / "volume.yaml", ConfigFiles().at("volume.yaml")));
  EXPECT_NE(dv.find("volume.hull.p_min_stored (missing)"), std::string::npos) << dv;
  EXPECT_NE(dv.find("volume.hull.p_minimum_stored (unknown key)"), std::string::npos) << dv;
}

TEST(ReconstructConfig, TheDefaultsFileGivesTheDefaultsBack) {
  ReconstructOptions o;
  o.report_frames = 7;  // every key of the file is applied: this one goes back to its default
  LoadReconstructOptions(kConfigDir / "reconstruct.yaml", &o);
  EXPECT_EQ(ToJson(o), ToJson(ReconstructOptions{}));
}

TEST(ReconstructConfig, AFileSetsOnlyTheOptionsItNames) {
  testing::TempDir dir("obscura_reconstruct_config_");
  std::ofstream(dir / "run.yaml") << "report_frames: 5\n"
                                     "frames: [3, 9]\n"
                                     "evidence:\n  sensor: {p_detect: 0.8, fusion: robust}\n"
                                     "  compensation:\n    sample_stride: 2\n"
                                     "occluder:\n  map:\n    model: {p_false_alarm: 0.07}\n"
                                     "multi_object:\n  localization: {column_sum: false}\n";
  ReconstructOptions o;
  LoadReconstructOptions(dir / "run.yaml", &o);
  ReconstructOptions expected;
  expected.report_frames = 5;
  expected.frames = FrameRange{3, 9};
  expected.evidence.sensor.p_detect = 0.8;
  expected.evidence.sensor.fusion = ViewFusion::kRobust;
  expected.evidence.compensation.sample_stride = 2;
  expected.occluder.map.model.p_false_alarm = 0.07;
  expected.multi_object.tracker.localization.column_sum = false;
  EXPECT_EQ(ToJson(o), ToJson(expected));
}

TEST(ReconstructConfig, ATypoOrAWrongTypeNamesFileAndKey) {
  testing::TempDir dir("obscura_reconstruct_config_");
  auto message = [&](const std::string& yaml) {
    std::ofstream(dir / "bad.yaml") << yaml;
    ReconstructOptions o;
    try {
      LoadReconstructOptions(dir / "bad.yaml", &o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  const std::string file = (dir / "bad.yaml").string();
  EXPECT_EQ(message("evidence:\n  sensor:\n    p_detekt: 0.8\n"),
            file + ": unknown key 'evidence.sensor.p_detekt' (config/*.yaml list every key)");
  EXPECT_NE(message("hull:\n  min_views: two\n").find(file + ": key 'hull.min_views': expected an integer"),
            std::string::npos);
  EXPECT_NE(message("report_frames: 2.5\n").find("key 'report_frames': expected an integer"), std::string::npos);
  EXPECT_NE(message("evidence:\n  sensor: {fusion: adaptive}\n").find("key 'evidence.sensor.fusion': expected"),
            std::string::npos);
  EXPECT_NE(message("frames: [1]\n").find("key 'frames': expected null or [first, last]"), std::string::npos);
  EXPECT_NE(message("hull: 3\n").find("key 'hull': expected a map"), std::string::npos);
}

}  // namespace
}  // namespace obscura
