// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.cc
/// @brief The multi-object options structs' fields by key (see options_fields.h).
#include "obscura/multiobject/options_fields.h"

#include "obscura/appearance/options_fields.h"
#include "obscura/volume/options_fields.h"

namespace obscura::multiobject {

void VisitOptions(OptionsVisitor& v, SensorOptions& o) { v.Value("p_detect", o.p_detect); }

void VisitOptions(OptionsVisitor& v, SoftPriorOptions& o) {
  v.Value("p_dynamic", o.p_dynamic);
  v.Value("p_dynamic_inside", o.p_dynamic_inside);
  v.Value("radius_m", o.radius_m);
  v.Value("sigma_m", o.sigma_m);
  v.Value("peak_weight", o.peak_weight);
  v.Value("floor_weight", o.floor_weight);
  v.Value("unlocalized_weight", o.unlocalized_weight);
  v.Value("unknown_weight", o.unknown_weight);
}

void VisitOptions(OptionsVisitor& v, DominantBufferOptions& o) {
  v.Value("p_min", o.p_min);
  v.Value("p_cap", o.p_cap);
}

void VisitOptions(OptionsVisitor& v, RefinedInferenceOptions& o) {
  v.Value("dominant_p_max", o.dominant_p_max);
  v.Value("exclusion_m", o.exclusion_m);
  v.Value("p_min", o.p_min);
  v.Value("passes", o.passes);
}

void VisitOptions(OptionsVisitor& v, LocalizationOptions& o) {
  v.Value("window_m", o.window_m);
  v.Value("p_label", o.p_label);
  v.Value("min_volume_m3", o.min_volume_m3);
  v.Value("column_sum", o.column_sum);
}

void VisitOptions(OptionsVisitor& v, DiscoveryOptions& o) {
  v.Value("min_volume_m3", o.min_volume_m3);
  v.Value("track_min_volume_m3", o.track_min_volume_m3);
  v.Value("boundary_margin_m", o.boundary_margin_m);
  v.Value("inside_margin_m", o.inside_margin_m);
  v.Value("min_track_frames", o.min_track_frames);
  v.Value("max_step_m", o.max_step_m);
  v.Value("p_label", o.p_label);
  v.Value("start_window_frames", o.start_window_frames);
  v.Value("start_min_volume_m3", o.start_min_volume_m3);
  v.Value("start_min_height_m", o.start_min_height_m);
  v.Value("start_min_top_m", o.start_min_top_m);
  v.Value("start_max_width_m", o.start_max_width_m);
  v.Value("start_max_color_change", o.start_max_color_change);
  v.Value("start_min_view_pixels", o.start_min_view_pixels);
}

void VisitOptions(OptionsVisitor& v, AppearanceLearningOptions& o) {
  v.Value("p_occluder", o.p_occluder);
  v.Value("min_pixels_per_view", o.min_pixels_per_view);
  v.Value("reid_min_log_ratio", o.reid_min_log_ratio);
  Section(v, "gmm", o.gmm);
}

void VisitOptions(OptionsVisitor& v, BlockRefinementOptions& o) {
  v.Value("enabled", o.enabled);
  v.Value("settled_p", o.settled_p);
  v.Value("fine_passes", o.fine_passes);
}

void VisitOptions(OptionsVisitor& v, MultiObjectOptions& o) {
  v.Value("p_active", o.p_active);
  v.Value("decided_empty_p", o.decided_empty_p);
  v.Value("p_min_stored", o.p_min_stored);
  v.Value("discover", o.discover);
  v.Value("absent_labels_to_unknown", o.absent_labels_to_unknown);
  Section(v, "blocks", o.blocks);
  Section(v, "sensor", o.sensor);
  Section(v, "prior", o.prior);
  Section(v, "dominant", o.dominant);
  Section(v, "refined", o.refined);
  Section(v, "localization", o.localization);
  Section(v, "discovery", o.discovery);
  Section(v, "appearance", o.appearance);
  Section(v, "hull", o.hull);
}

}  // namespace obscura::multiobject
