// SPDX-License-Identifier: Apache-2.0
/// @file reconstruct_options.cc
/// @brief ReconstructOptions: validation (Check) and the run.json "parameters" object (ToJson).
#include <cmath>
#include <string>

#include "obscura/pipeline/reconstruct.h"

namespace obscura {

bool ReconstructOccluderOptions::Check(std::string* error) const {
  if (every < 1) {
    *error = "every must be >= 1, got " + std::to_string(every);
    return false;
  }
  std::string sub;
  if (!map.Check(&sub)) {
    *error = "map: " + sub;
    return false;
  }
  if (!integrator.Check(&sub)) {
    *error = "integrator: " + sub;
    return false;
  }
  if (!prior.Check(&sub)) {
    *error = "prior: " + sub;
    return false;
  }
  if (!(thresholds.p_threshold > 0 && thresholds.p_threshold < 1) ||
      !(thresholds.reliability_min >= 0 && thresholds.reliability_min < 1)) {
    *error = "thresholds: p_threshold must be in (0, 1) and reliability_min in [0, 1)";
    return false;
  }
  return true;
}

bool ReconstructOptions::Check(std::string* error) const {
  if (out_dir.empty()) {
    *error = "out_dir is required";
    return false;
  }
  if (!(label_threshold > 0 && label_threshold < 1)) {
    *error = "label_threshold must be in (0, 1), got " + std::to_string(label_threshold);
    return false;
  }
  if (max_frames_in_flight < 1) {
    *error = "max_frames_in_flight must be >= 1, got " + std::to_string(max_frames_in_flight);
    return false;
  }
  if (report_frames < 1) {
    *error = "report_frames must be >= 1, got " + std::to_string(report_frames);
    return false;
  }
  if (report_thumbnail_width < 32) {
    *error = "report_thumbnail_width must be >= 32, got " + std::to_string(report_thumbnail_width);
    return false;
  }
  if (std::abs(hull.p_object_prior - evidence.sensor.p_object_prior) > 1e-12) {
    *error = "hull.p_object_prior (" + std::to_string(hull.p_object_prior) +
             ") and evidence.sensor.p_object_prior (" + std::to_string(evidence.sensor.p_object_prior) +
             ") must be equal: they are the same prior p(G = 1) of eq. (24)";
    return false;
  }
  std::string sub;
  if (!mesh.Check(&sub)) {
    *error = "mesh: " + sub;
    return false;
  }
  if (!evidence.Check(&sub)) {
    *error = "evidence: " + sub;
    return false;
  }
  if (!appearance.Check(&sub)) {
    *error = "appearance: " + sub;
    return false;
  }
  if (!hull.Check(&sub)) {
    *error = "hull: " + sub;
    return false;
  }
  if (!occluder.Check(&sub)) {
    *error = "occluder: " + sub;
    return false;
  }
  if (multi_object.enabled && !multi_object.Check(&sub)) {
    *error = "multi_object: " + sub;
    return false;
  }
  if (!budget.Check(&sub)) {
    *error = "budget: " + sub;
    return false;
  }
  if (checkpoint_every < 0) {
    *error = "checkpoint_every must be >= 0 (0: no checkpoints), got " + std::to_string(checkpoint_every);
    return false;
  }
  return true;
}

nlohmann::json ToJson(const ReconstructOptions& o) {
  nlohmann::json j;
  j["out_dir"] = o.out_dir.string();
  j["frames"] = o.frames ? nlohmann::json{o.frames->first, o.frames->last} : nlohmann::json(nullptr);
  j["use_masks"] = o.use_masks;
  j["models_dir"] = o.models_dir.string();
  j["meshes"] = o.meshes;
  j["mesh"] = {{"isovalue", o.mesh.isovalue}, {"adaptivity", o.mesh.adaptivity}, {"binary", o.mesh.binary}};
  j["label_threshold"] = o.label_threshold;
  j["max_frames_in_flight"] = o.max_frames_in_flight;
  j["report"] = o.report;
  j["report_frames"] = o.report_frames;
  j["report_thumbnail_width"] = o.report_thumbnail_width;
  const SilhouetteSensorOptions& sensor = o.evidence.sensor;
  const ColorCompensationOptions& color = o.evidence.compensation;
  j["evidence"] = {{"sensor",
                    {{"p_detect", sensor.p_detect},
                     {"p_object_prior", sensor.p_object_prior},
                     {"fusion", ToString(sensor.fusion)},
                     {"p_view_miss", sensor.p_view_miss}}},
                   {"uniform_weight", o.evidence.uniform_weight},
                   {"estimate_view_miss", o.evidence.estimate_view_miss},
                   {"view_miss_sample_frames", o.evidence.view_miss_sample_frames},
                   {"view_miss",
                    {{"sample_spacing_m", o.evidence.view_miss.sample_spacing_m},
                     {"max_sample_points", o.evidence.view_miss.max_sample_points},
                     {"initial_p_view_miss", o.evidence.view_miss.initial_p_view_miss},
                     {"min_p_view_miss", o.evidence.view_miss.min_p_view_miss},
                     {"max_p_view_miss", o.evidence.view_miss.max_p_view_miss},
                     {"max_iterations", o.evidence.view_miss.max_iterations},
                     {"tolerance", o.evidence.view_miss.tolerance},
                     {"min_support_voxels", o.evidence.view_miss.min_support_voxels},
                     {"cell_size_px", o.evidence.view_miss.cell_size_px},
                     {"cell_prior_voxels", o.evidence.view_miss.cell_prior_voxels},
                     {"hierarchical_cell_prior", o.evidence.view_miss.hierarchical_cell_prior},
                     {"scale_steps", o.evidence.view_miss.scale_steps},
                     {"max_scale", o.evidence.view_miss.max_scale}}},
                   {"compensation",
                    {{"enabled", color.enabled},
                     {"iterations", color.iterations},
                     {"inlier_mahalanobis", color.inlier_mahalanobis},
                     {"min_level", color.min_level},
                     {"max_level", color.max_level},
                     {"min_gain", color.min_gain},
                     {"max_gain", color.max_gain},
                     {"min_inlier_fraction", color.min_inlier_fraction},
                     {"sample_stride", color.sample_stride}}},
                   {"shadow",
                    {{"enabled", o.evidence.shadow.enabled},
                     {"min_attenuation", o.evidence.shadow.min_attenuation},
                     {"max_attenuation", o.evidence.shadow.max_attenuation},
                     {"prior", o.evidence.shadow.prior},
                     {"extra_sigma", o.evidence.shadow.extra_sigma},
                     {"relit", o.evidence.shadow.relit}}}};
  const ColorGmmOptions& gmm = o.appearance.gmm;
  j["appearance"] = {{"reuse", o.appearance.reuse},
                     {"background",
                      {{"variance_floor", o.appearance.background.variance_floor},
                       {"min_frames", o.appearance.background.min_frames},
                       {"frame_stride", o.appearance.background.frame_stride}}},
                     {"gmm",
                      {{"components", gmm.components},
                       {"covariance_floor", gmm.covariance_floor},
                       {"max_iterations", gmm.max_iterations},
                       {"epsilon", gmm.epsilon},
                       {"max_training_samples", gmm.max_training_samples},
                       {"min_samples_per_component", gmm.min_samples_per_component},
                       {"lut_bins", gmm.lut_bins},
                       {"seed", gmm.seed}}}};
  j["hull"] = {{"dense", o.hull.dense},
               {"coarsest_voxel_size_m", o.hull.coarsest_voxel_size_m},
               {"p_object_prior", o.hull.p_object_prior},
               {"logit_offset", o.hull.logit_offset},
               {"min_views", o.hull.min_views},
               {"p_min_stored", o.hull.p_min_stored},
               {"p_uncertain_low", o.hull.p_uncertain_low},
               {"p_uncertain_high", o.hull.p_uncertain_high},
               {"max_tile_error_p", o.hull.max_tile_error_p},
               {"threaded", o.hull.threaded}};
  const ReconstructOccluderOptions& occ = o.occluder;
  const OccluderModelOptions& model = occ.map.model;
  j["occluder"] = {{"enabled", occ.enabled},
                   {"use_prior", occ.use_prior},
                   {"every", occ.every},
                   {"continue_from", occ.continue_from.string()},
                   {"map",
                    {{"resolution_m", occ.map.resolution_m},
                     {"max_map_mb", occ.map.max_map_mb},
                     {"model",
                      {{"p_occluder_prior", model.p_occluder_prior},
                       {"p_detect", model.p_detect},
                       {"p_false_alarm", model.p_false_alarm},
                       {"p_correlation", model.p_correlation},
                       {"p_dynamic_given_occluder", model.p_dynamic_given_occluder}}}}},
                   {"integrator",
                    {{"p_dynamic_min", occ.integrator.p_dynamic_min},
                     {"min_views", occ.integrator.min_views},
                     {"corroborate", occ.integrator.corroborate},
                     {"p_view_miss", occ.integrator.p_view_miss},
                     {"chunk_voxels", occ.integrator.chunk_voxels},
                     {"batched_tree_insert", occ.integrator.batched_tree_insert},
                     {"threaded", occ.integrator.threaded}}},
                   {"prior",
                    {{"reliability_min", occ.prior.reliability_min},
                     {"p_occluder_min", occ.prior.p_occluder_min},
                     {"p_dynamic_given_occluder", occ.prior.p_dynamic_given_occluder},
                     {"soft_reliability", occ.prior.soft_reliability}}},
                   {"thresholds",
                    {{"p_threshold", occ.thresholds.p_threshold},
                     {"reliability_min", occ.thresholds.reliability_min}}}};
  const multiobject::MultiObjectOptions& mo = o.multi_object.tracker;
  j["multi_object"] = {{"enabled", o.multi_object.enabled},
                       {"label_threshold", o.multi_object.label_threshold},
                       {"p_active", mo.p_active},
                       {"p_min_stored", mo.p_min_stored},
                       {"decided_empty_p", mo.decided_empty_p},
                       {"localization_column_sum", mo.localization.column_sum},
                       {"discover", mo.discover},
                       {"blocks",
                        {{"enabled", mo.blocks.enabled},
                         {"settled_p", mo.blocks.settled_p},
                         {"fine_passes", mo.blocks.fine_passes}}}};
  j["checkpoint_every"] = o.checkpoint_every;
  j["resume"] = o.resume;
  j["budget"] = {{"memory_budget_gib", o.budget.memory_budget_gib}, {"max_voxels", o.budget.max_voxels}};
  return j;
}

}  // namespace obscura
