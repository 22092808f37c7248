// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.cc
/// @brief The appearance options structs' fields by key (see options_fields.h). A new field is
///        listed here once; run.json, --config and the config test then know it.
#include "obscura/appearance/options_fields.h"

#include <stdexcept>

namespace obscura {

void VisitOptions(OptionsVisitor& v, SilhouetteSensorOptions& o) {
  v.Value("p_detect", o.p_detect);
  v.Value("p_object_prior", o.p_object_prior);
  v.Custom(
      "fusion", [&] { return nlohmann::json(ToString(o.fusion)); },
      [&](const nlohmann::json& j) {
        if (!j.is_string() || !ParseViewFusion(j.get<std::string>(), &o.fusion))
          throw std::invalid_argument("expected independent, consistent or robust, got " + j.dump());
      });
  v.Value("p_view_miss", o.p_view_miss);
}

void VisitOptions(OptionsVisitor& v, ColorCompensationOptions& o) {
  v.Value("enabled", o.enabled);
  v.Value("iterations", o.iterations);
  v.Value("inlier_mahalanobis", o.inlier_mahalanobis);
  v.Value("min_level", o.min_level);
  v.Value("max_level", o.max_level);
  v.Value("min_gain", o.min_gain);
  v.Value("max_gain", o.max_gain);
  v.Value("min_inlier_fraction", o.min_inlier_fraction);
  v.Value("sample_stride", o.sample_stride);
}

void VisitOptions(OptionsVisitor& v, ShadowModelOptions& o) {
  v.Value("enabled", o.enabled);
  v.Value("min_attenuation", o.min_attenuation);
  v.Value("max_attenuation", o.max_attenuation);
  v.Value("prior", o.prior);
  v.Value("extra_sigma", o.extra_sigma);
  v.Value("relit", o.relit);
  v.Value("texture_gate", o.texture_gate);
  v.Value("texture_window_px", o.texture_window_px);
  v.Value("texture_min_snr", o.texture_min_snr);
  v.Value("texture_min_ncc", o.texture_min_ncc);
}

void VisitOptions(OptionsVisitor& v, ViewMissEstimationOptions& o) {
  v.Value("sample_spacing_m", o.sample_spacing_m);
  v.Value("max_sample_points", o.max_sample_points);
  v.Value("initial_p_view_miss", o.initial_p_view_miss);
  v.Value("min_p_view_miss", o.min_p_view_miss);
  v.Value("max_p_view_miss", o.max_p_view_miss);
  v.Value("max_iterations", o.max_iterations);
  v.Value("tolerance", o.tolerance);
  v.Value("min_support_voxels", o.min_support_voxels);
  v.Value("cell_size_px", o.cell_size_px);
  v.Value("cell_prior_voxels", o.cell_prior_voxels);
  v.Value("hierarchical_cell_prior", o.hierarchical_cell_prior);
  v.Value("scale_steps", o.scale_steps);
  v.Value("max_scale", o.max_scale);
}

void VisitOptions(OptionsVisitor& v, ForegroundEvidenceOptions& o) {
  Section(v, "sensor", o.sensor);
  Section(v, "compensation", o.compensation);
  v.Value("background_neighborhood_radius_px", o.background_neighborhood_radius_px);
  v.Value("neighborhood_skip_margin", o.neighborhood_skip_margin);
  Section(v, "shadow", o.shadow);
  v.Value("uniform_weight", o.uniform_weight);
  v.Value("estimate_view_miss", o.estimate_view_miss);
  v.Value("view_miss_sample_frames", o.view_miss_sample_frames);
  Section(v, "view_miss", o.view_miss);
}

void VisitOptions(OptionsVisitor& v, BackgroundModelOptions& o) {
  v.Value("variance_floor", o.variance_floor);
  v.Value("variance_prior_frames", o.variance_prior_frames);
  v.Value("min_frames", o.min_frames);
  v.Value("frame_stride", o.frame_stride);
}

void VisitOptions(OptionsVisitor& v, ColorGmmOptions& o) {
  v.Value("components", o.components);
  v.Value("covariance_floor", o.covariance_floor);
  v.Value("max_iterations", o.max_iterations);
  v.Value("epsilon", o.epsilon);
  v.Value("max_training_samples", o.max_training_samples);
  v.Value("min_samples_per_component", o.min_samples_per_component);
  v.Value("lut_bins", o.lut_bins);
  v.Value("seed", o.seed);
}

void VisitOptions(OptionsVisitor& v, AppearanceStoreOptions& o) {
  v.Value("reuse", o.reuse);
  v.Value("skip_outside_volume", o.skip_outside_volume);
  Section(v, "background", o.background);
  Section(v, "gmm", o.gmm);
}

}  // namespace obscura
