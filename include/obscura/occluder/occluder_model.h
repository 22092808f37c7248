// SPDX-License-Identifier: Apache-2.0
/// @file occluder_model.h
/// @brief The static-occluder sensor model of Guan, Franco & Pollefeys (IJCV 2010), Sect. 3.1,
///        eqs. (1)-(11), in closed form per voxel, view and frame.
///
/// For a voxel X, a view i and a frame t, the viewing line of X is summarized by three components
/// in visibility order: the dominant dynamic voxel in front of X (X̂, probability P_Ĝ), X itself
/// (P_G) and the dominant dynamic voxel behind X (X̌, P_Ǧ) (Sect. 3.1.1). The pixel colour enters
/// only through the two silhouette likelihoods p(I | S = 0, B) (background) and p(I | S = 1)
/// (uniform); since every term is linear in them, only their ratio matters, and we pass the
/// "foreground share" m = L_1 / (L_0 + L_1) in [0, 1] (see foreground_share.h).
///
/// FrameEvidence() returns log F_t(1) - log F_t(0) of eq. (10): the log-odds increment of
/// p(O = 1 | ·) contributed by one frame. The posterior over all frames is
/// logit p(O | all) = logit P_o + Σ_t FrameEvidence_t, which is what the occluder map accumulates.
/// All arithmetic is in double precision; every per-view term is bounded below by
/// min(P_fa, 1 - P_d, 1/2), so products over up to 32 views cannot underflow.
#pragma once

#include <string>
#include <vector>

namespace obscura {

/// Constants of the occluder model (method part B; the paper says results are insensitive to
/// their exact values). Mirrored in config/occluder.yaml.
struct OccluderModelOptions {
  /// P_o: prior p(O = 1) of a voxel being a static occluder, also used for p(Ô) and p(Ǒ) (eq. 1).
  /// The value of unknown space in the exported map.
  double p_occluder_prior = 0.1;
  /// P_d: p(S = 1 | first non-empty component is dynamic and not occluder) (eq. 9).
  double p_detect = 0.9;
  /// P_fa: p(S = 1 | nothing, or an occluder, is the first non-empty component) (eq. 8).
  double p_false_alarm = 0.05;
  /// P_c: p(H = 1), the prior correlation between visual-hull and occluder occupancy (eq. 2).
  double p_correlation = 0.9;
  /// P_Go: p(G = 1 | H = 1, O = 1), visual-hull occupancy inside a known occluder (eq. 5).
  double p_dynamic_given_occluder = 0.01;
  /// Returns false and sets *error when a value is outside (0, 1) (P_c may be 0 or 1).
  bool Check(std::string* error) const;
};

/// The viewing-line summary of one voxel in one view at one frame.
struct ViewObservation {
  double p_front = 0;           ///< P_Ĝ: max p(G) of dynamic voxels in front of X on the line
  double p_back = 0;            ///< P_Ǧ: max p(G) of dynamic voxels behind X on the line
  double foreground_share = 0;  ///< m = L_1 / (L_0 + L_1) at the pixel where X projects
};

/// P_S(S = 1 | o, g) of eqs. (8)-(9).
double SilhouetteProbability(const OccluderModelOptions& model, int o, int g);

/// E(o, g) = Σ_S p(I | S) P_S(S | o, g) with p(I | S = 0) = 1 - m, p(I | S = 1) = m (eq. 6-9).
double SensorTerm(const OccluderModelOptions& model, int o, int g, double foreground_share);

/// p(G = 1 | O = o) for a component whose occlusion-free dynamic probability is p_dynamic
/// (eqs. 2-5, H marginalized): P_G for o = 0, (1 - P_c) P_G + P_c P_Go for o = 1.
double DynamicGivenOccluder(const OccluderModelOptions& model, int o, double p_dynamic);

/// 𝒫_i^t(O, G) of eq. (11) for one view: the pixel likelihood with the front and back components
/// marginalized, given the state (o, g) of X itself. Visibility order X̂, X, X̌ (eq. 7).
double PerViewTerm(const OccluderModelOptions& model, const ViewObservation& view, int o, int g);
/// All four 𝒫_i^t(o, g) at once: out[o][g].
void PerViewTerms(const OccluderModelOptions& model, const ViewObservation& view, double out[2][2]);

/// log F_t(1) - log F_t(0) of eq. (10) for one frame: F_t(O) = Σ_G p(G | O) Π_i 𝒫_i^t(O, G).
/// `p_dynamic` is P_G at X (occlusion-free dynamic probability of part A). Views that do not see
/// X are simply not passed.
double FrameEvidence(const OccluderModelOptions& model, double p_dynamic,
                     const ViewObservation* views, int num_views);
inline double FrameEvidence(const OccluderModelOptions& model, double p_dynamic,
                            const std::vector<ViewObservation>& views) {
  return FrameEvidence(model, p_dynamic, views.data(), static_cast<int>(views.size()));
}

/// The per-view contribution to reliability R (eq. 12): (1 - P_Ĝ) P_Ǧ, "X unobstructed and in
/// front of a dynamic object". (The printed eq. 12 repeats a hat; the text means front and back.)
inline double ReliabilityTerm(const ViewObservation& view) {
  return (1.0 - view.p_front) * view.p_back;
}

double Logit(double p);
double Sigmoid(double logit);

}  // namespace obscura
