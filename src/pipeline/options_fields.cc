// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.cc
/// @brief `obscura reconstruct`'s options by key (see options_fields.h).
#include "obscura/pipeline/options_fields.h"

#include "obscura/appearance/options_fields.h"
#include "obscura/multiobject/options_fields.h"
#include "obscura/occluder/options_fields.h"
#include "obscura/volume/options_fields.h"

namespace obscura {

void VisitOptions(OptionsVisitor& v, ResourceBudgetOptions& o) {
  v.Value("memory_budget_gib", o.memory_budget_gib);
  v.Value("max_voxels", o.max_voxels);
}

void VisitOptions(OptionsVisitor& v, ReconstructOccluderOptions& o) {
  v.Value("enabled", o.enabled);
  v.Value("use_prior", o.use_prior);
  v.Value("corroborate_with_view_miss", o.corroborate_with_view_miss);
  v.Value("corroborate_with_map", o.corroborate_with_map);
  v.Value("every", o.every);
  v.Value("continue_from", o.continue_from);
  Section(v, "map", o.map);
  Section(v, "integrator", o.integrator);
  Section(v, "prior", o.prior);
  Section(v, "thresholds", o.thresholds);
}

void VisitOptions(OptionsVisitor& v, MultiObjectStageOptions& o) {
  v.Value("enabled", o.enabled);
  v.Value("label_threshold", o.label_threshold);
  multiobject::VisitOptions(v, o.tracker);
}

void VisitOptions(OptionsVisitor& v, ReconstructOptions& o) {
  v.Value("out_dir", o.out_dir);
  FrameRangeField(v, "frames", o.frames);
  v.Value("use_masks", o.use_masks);
  v.Value("models_dir", o.models_dir);
  v.Value("meshes", o.meshes);
  Section(v, "mesh", o.mesh);
  v.Value("label_threshold", o.label_threshold);
  v.Value("max_frames_in_flight", o.max_frames_in_flight);
  v.Value("report", o.report);
  v.Value("report_frames", o.report_frames);
  v.Value("report_thumbnail_width", o.report_thumbnail_width);
  Section(v, "evidence", o.evidence);
  Section(v, "appearance", o.appearance);
  Section(v, "hull", o.hull);
  Section(v, "occluder", o.occluder);
  Section(v, "multi_object", o.multi_object);
  v.Value("checkpoint_every", o.checkpoint_every);
  v.Value("resume", o.resume);
  Section(v, "budget", o.budget);
}

nlohmann::json ToJson(const ReconstructOptions& options) { return OptionsTree(options); }

void LoadReconstructOptions(const std::filesystem::path& file, ReconstructOptions* options) {
  ApplyOptionsTree(LoadYamlTree(file), options, file.string());
}

}  // namespace obscura
