// SPDX-License-Identifier: Apache-2.0
/// @file cmd_occluder.cc
/// @brief `obscura occluder info | export | merge`: inspect, convert and combine occluder maps
///        (occluder/occluder.ot, docs/occluder.md).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <memory>
#include <string>
#include <vector>

#include "command_registry.h"
#include "obscura/core/error.h"
#include "obscura/occluder/occluder_export.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/occluder/reliability_diagnosis.h"
#include <openvdb/openvdb.h>

namespace {

struct ThresholdArgs {
  double p_threshold = 0.5;
  double reliability_min = 0.8;
  obscura::OccluderThresholds Get() const { return {p_threshold, reliability_min}; }
};

void AddThresholds(CLI::App* cmd, ThresholdArgs* t) {
  cmd->add_option("--p-threshold", t->p_threshold, "Occupied when p(O) exceeds this")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--reliability-min", t->reliability_min, "Reliable when R exceeds this (eq. 12)")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
}

void SetupOccluder(CLI::App& root) {
  auto* cmd = root.add_subcommand("occluder", "Inspect, export and merge static-occluder maps (.ot)");
  cmd->require_subcommand(1);

  auto* info = cmd->add_subcommand("info", "Resolution, voxels, occupied / reliable volume, frames");
  auto info_path = std::make_shared<std::string>();
  auto info_json = std::make_shared<bool>(false);
  auto info_t = std::make_shared<ThresholdArgs>();
  info->add_option("map", *info_path, "occluder.ot")->required();
  info->add_flag("--json", *info_json, "Print JSON instead of text");
  auto info_box = std::make_shared<std::vector<double>>();
  info->add_option("--box", *info_box,
                   "Also count the voxels whose centres lie in this world box (metres): "
                   "XMIN YMIN ZMIN XMAX YMAX ZMAX (e.g. an arch's passage)")
      ->expected(6);
  AddThresholds(info, info_t.get());
  info->callback([info_path, info_json, info_t, info_box] {
    const obscura::OccluderMap map = obscura::OccluderMap::Load(*info_path);
    const obscura::OccluderMapInfo i = map.Info(info_t->Get());
    nlohmann::json box;
    if (!info_box->empty()) {
      const std::vector<double>& b = *info_box;
      const double res = map.resolution_m();
      long lattice = 1;
      for (int a = 0; a < 3; ++a) {  // lattice centres (i * res) inside [min, max], same test as below
        long count = 0;
        for (long i = static_cast<long>(std::floor(b[a] / res)) - 1;
             i <= static_cast<long>(std::ceil(b[3 + a] / res)) + 1; ++i)
          count += static_cast<double>(i) * res >= b[a] && static_cast<double>(i) * res <= b[3 + a];
        lattice *= count;
      }
      long with = 0, occupied = 0, reliable = 0, free = 0;
      double sum_p = 0;
      const obscura::OccluderThresholds t = info_t->Get();
      map.ForEachVoxel([&](const Eigen::Vector3i& ijk, const obscura::OccluderVoxelState& s) {
        for (int a = 0; a < 3; ++a) {
          const double x = static_cast<double>(ijk[a]) * res;
          if (x < b[a] || x > b[3 + a]) return;
        }
        ++with;
        sum_p += s.p_occluder;
        if (s.p_occluder > t.p_threshold) {
          ++occupied;
          if (s.reliability > t.reliability_min) ++reliable;
        }
        if (s.p_occluder < 0.5 * map.options().model.p_occluder_prior) ++free;
      });
      box = {{"min", {b[0], b[1], b[2]}}, {"max", {b[3], b[4], b[5]}}, {"lattice_voxels", lattice},
             {"voxels_with_evidence", with}, {"occupied", occupied}, {"reliable", reliable},
             {"free", free}, {"mean_p_with_evidence", with ? sum_p / with : 0.0}};
    }
    if (*info_json) {
      nlohmann::json j = obscura::ToJson(i);
      if (!box.is_null()) j["box"] = box;
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << obscura::ToText(i);
      if (!box.is_null())
        std::cout << "box voxels:          " << box["lattice_voxels"] << " lattice, "
                  << box["voxels_with_evidence"] << " with evidence, " << box["occupied"]
                  << " occupied, " << box["reliable"] << " reliable, " << box["free"]
                  << " free (mean p " << box["mean_p_with_evidence"] << ")\n";
    }
  });

  auto* exp = cmd->add_subcommand("export", "Convert an occluder.ot to .bt (octovis) or .vdb");
  auto exp_in = std::make_shared<std::string>();
  auto exp_out = std::make_shared<std::string>();
  auto exp_reliable = std::make_shared<bool>(false);
  auto exp_json = std::make_shared<bool>(false);
  auto exp_t = std::make_shared<ThresholdArgs>();
  exp->add_option("map", *exp_in, "occluder.ot")->required();
  exp->add_option("output", *exp_out, "OUT.bt, OUT.vdb or OUT.ot")->required();
  exp->add_flag("--reliable-only", *exp_reliable, "Export only voxels with R > --reliability-min");
  exp->add_flag("--json", *exp_json, "Print what was written as JSON");
  AddThresholds(exp, exp_t.get());
  exp->callback([exp_in, exp_out, exp_reliable, exp_t, exp_json] {
    const obscura::OccluderMap map = obscura::OccluderMap::Load(*exp_in);
    obscura::OccluderExportOptions options;
    options.reliable_only = *exp_reliable;
    options.thresholds = exp_t->Get();
    obscura::ExportOccluder(map, *exp_out, options);
    if (*exp_json) std::cout << nlohmann::json{{"output", *exp_out}, {"voxels", map.NumVoxels()}}.dump(2) << "\n";
    else std::cout << "wrote " << *exp_out << " (" << map.NumVoxels() << " voxels)\n";
  });

  auto* merge = cmd->add_subcommand(
      "merge", "Sum the evidence of maps over disjoint frame ranges: merge A.ot B.ot [...] OUT.ot");
  auto merge_paths = std::make_shared<std::vector<std::string>>();
  auto merge_json = std::make_shared<bool>(false);
  merge->add_option("maps", *merge_paths, "input maps, then the output map")->required()->expected(3, -1);
  merge->add_flag("--json", *merge_json, "Print what was written as JSON");
  merge->callback([merge_paths, merge_json] {
    const std::vector<std::string>& p = *merge_paths;
    const std::string& out = p.back();
    if (std::filesystem::path(out).extension() != ".ot")
      throw obscura::UsageError("merge output must be an .ot file: " + out);
    obscura::OccluderMap merged = obscura::OccluderMap::Load(p.front());
    for (size_t i = 1; i + 1 < p.size(); ++i) {
      try {
        merged.Merge(obscura::OccluderMap::Load(p[i]));
      } catch (const obscura::InputError& e) {
        throw obscura::InputError(p[i] + ": " + e.what());
      }
    }
    merged.Save(out);
    if (*merge_json)
      std::cout << nlohmann::json{{"output", out}, {"frames", merged.frames().size()}, {"voxels", merged.NumVoxels()}}.dump(2)
                << "\n";
    else
      std::cout << "wrote " << out << " (" << merged.frames().size() << " frames, " << merged.NumVoxels()
                << " voxels)\n";
  });

  auto* diag = cmd->add_subcommand(
      "diagnose", "Why voxels are (not) reliable: R's terms per voxel and view against a true occluder grid");
  auto diag_map = std::make_shared<std::string>();
  auto diag_truth = std::make_shared<std::string>();
  auto diag_t = std::make_shared<ThresholdArgs>();
  diag->add_option("map", *diag_map, "occluder.ot")->required();
  diag->add_option("truth", *diag_truth, "gt/occluder.vdb (FloatGrid 'occluder', > 0.5 inside)")->required();
  AddThresholds(diag, diag_t.get());
  diag->callback([diag_map, diag_truth, diag_t] {
    const obscura::OccluderMap map = obscura::OccluderMap::Load(*diag_map);
    openvdb::initialize();
    openvdb::FloatGrid::Ptr truth;
    try {
      openvdb::io::File file(*diag_truth);
      file.open();
      truth = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("occluder"));
    } catch (const std::exception& e) {
      throw obscura::InputError(*diag_truth + ": cannot read FloatGrid 'occluder': " + e.what());
    }
    if (!truth) throw obscura::InputError(*diag_truth + ": 'occluder' is not a FloatGrid");
    const double h = truth->transform().voxelSize()[0];
    std::cout << obscura::ToText(obscura::DiagnoseReliability(map, *truth, h, diag_t->Get()));
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupOccluder);
