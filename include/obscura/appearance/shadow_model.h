// SPDX-License-Identifier: Apache-2.0
/// @file shadow_model.h
/// @brief Cast shadows as part of the background label: a darker copy of the background colour.
///
/// A background pixel in the shadow of a dynamic object keeps its chromaticity and loses
/// brightness: I ≈ α (g ⊙ μ_B) with an attenuation α ∈ [min_attenuation, max_attenuation]
/// (Horprasert et al. 1999's brightness / chromaticity split, in probabilistic form). With a
/// uniform prior on α and the background noise scaled by α plus an isotropic `extra_sigma` for the
/// colour shift of the ambient light that fills shadows, the shadow density of a pixel is
///   L_sh(I) = (1/Δα) ∫ N(I; α m, α² Σ + s² 1) dα,   m = g ⊙ μ_B, Δα = max - min attenuation,
/// evaluated by Laplace's method at the weighted least-squares α* (clamped to the range):
///   L_sh(I) ≈ N(I; α* m, Σ*) · min(1, √(2π) σ_α / Δα),   σ_α² = 1 / Σ_c m_c² / Σ*_c.
/// The background label then has L_∅ = (1 - p_s) N(I; m, Σ) + p_s L_sh(I) with p_s = `prior`.
///
/// Relit background (`relit`, session 9): the reverse change, a pixel that was in a static object's
/// shadow while the background was learned and is lit now (the sun drifts), is the same model
/// with a brightening factor β = 1/α ∈ [1/max_attenuation, 1/min_attenuation] (uniform prior on
/// β, Laplace's method as above; a channel clipped at 255 whose prediction β m_c exceeds 255
/// agrees with it). The branch is picked by the side of 1 of the unclamped α* (the two ranges are
/// disjoint, so the other branch's Laplace term is negligible), and both share the prior p_s
/// (the background label's total weight is then at most 1 + p_s: a factor <= log 1.05 nats).
///
/// Failure mode (documented, inherent): an object whose colour is a darker copy of the
/// background behind it (dark grey clothes on grey pavement) reads as shadow in that view; the
/// other views still see it (the hull multiplies evidence over views). With `relit` the same holds
/// for an object that is a brighter copy of the background (light grey clothes on dark grey).
#pragma once

#include <limits>
#include <opencv2/core.hpp>
#include <string>

namespace obscura {

class BackgroundModel;

struct ShadowModelOptions {
  /// Include shadows in the background label. On `plaza` (synthetic, sun shadows and a drifting
  /// sun) it raises the per-view pixel IoU of the evidence from 0.46 to 0.77 (false positives
  /// 2.1 % -> 0.26 %, recall 0.99 -> 0.88); on uu-infomcv-1person it removes the floor shadows
  /// but also eats into the dark, low-saturation horse mask and shirt (docs/appearance.md).
  bool enabled = true;
  /// Attenuation range of a shadow (I / background brightness); < 10 % darkening is left to the
  /// Gaussian and the gain compensation. The lower bound trades shadow depth against confusing
  /// dark objects with shadows: at 0.3, dark clothes in front of a white wall read as shadow in
  /// uu-infomcv-1person; at 0.5 the person stays whole and the soft floor shadows are removed.
  /// Deep outdoor sun shadows (ambient / (ambient + direct) < 0.5 before the camera's gamma) stay
  /// foreground.
  double min_attenuation = 0.5;
  double max_attenuation = 0.9;
  /// p_s: prior probability that a background pixel is shadowed by a dynamic object.
  double prior = 0.05;
  /// Extra per-channel standard deviation in shadow, 8-bit levels (colour of the ambient light;
  /// the order of the variance floor).
  double extra_sigma = 4.0;
  /// Also explain brightening by β ∈ [1/max_attenuation, 1/min_attenuation] as background (a
  /// static shadow of the background frames that the sun has left; see the file comment).
  bool relit = true;
  /// Texture consistency (shadow_texture.h, issue #21): the shadow and relit branches are refused
  /// where the background is textured (local luminance variance >= texture_min_snr x its noise)
  /// and the frame's texture does not correlate with it (ncc < texture_min_ncc) over a
  /// (2 texture_window_px + 1)² window. Keeps grey and dark clothes that are darker copies of the
  /// background's colour from reading as shadow.
  bool texture_gate = false;
  int texture_window_px = 2;
  double texture_min_snr = 4.0;
  double texture_min_ncc = 0.5;
  bool Check(std::string* error) const;
};

/// log L_sh per pixel of an 8UC3 BGR frame (CV_32FC1, natural log per level^3), with the gain
/// `gain_bgr` on the background mean. Row-parallel. If `skip_map` (CV_32FC1, e.g. the
/// background Gaussian's log density) is given, pixels where it is >= `skip_at_least` are not
/// evaluated and get -inf (used where the shadow term cannot change the outcome).
cv::Mat ShadowLogLikelihood(const cv::Mat& bgr, const BackgroundModel& background,
                            const cv::Vec3f& gain_bgr, const ShadowModelOptions& options,
                            const cv::Mat& skip_map = cv::Mat(),
                            float skip_at_least = std::numeric_limits<float>::infinity());

}  // namespace obscura
