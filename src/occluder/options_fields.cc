// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.cc
/// @brief The occluder options structs' fields by key (see options_fields.h).
#include "obscura/occluder/options_fields.h"

namespace obscura {

void VisitOptions(OptionsVisitor& v, OccluderModelOptions& o) {
  v.Value("p_occluder_prior", o.p_occluder_prior);
  v.Value("p_detect", o.p_detect);
  v.Value("p_false_alarm", o.p_false_alarm);
  v.Value("p_correlation", o.p_correlation);
  v.Value("p_dynamic_given_occluder", o.p_dynamic_given_occluder);
}

void VisitOptions(OptionsVisitor& v, OccluderMapOptions& o) {
  v.Value("resolution_m", o.resolution_m);
  v.Value("max_map_mb", o.max_map_mb);
  Section(v, "model", o.model);
}

void VisitOptions(OptionsVisitor& v, OccluderIntegratorOptions& o) {
  v.Value("p_dynamic_min", o.p_dynamic_min);
  v.Value("min_views", o.min_views);
  v.Value("corroborate", o.corroborate);
  v.Value("p_view_miss", o.p_view_miss);
  v.Value("chunk_voxels", o.chunk_voxels);
  v.Value("threaded", o.threaded);
  v.Value("batched_tree_insert", o.batched_tree_insert);
  v.Value("cull_frusta", o.cull_frusta);
}

void VisitOptions(OptionsVisitor& v, OcclusionPriorOptions& o) {
  v.Value("reliability_min", o.reliability_min);
  v.Value("p_occluder_min", o.p_occluder_min);
  v.Value("p_dynamic_given_occluder", o.p_dynamic_given_occluder);
  v.Value("soft_reliability", o.soft_reliability);
}

void VisitOptions(OptionsVisitor& v, OccluderThresholds& o) {
  v.Value("p_threshold", o.p_threshold);
  v.Value("reliability_min", o.reliability_min);
}

}  // namespace obscura
