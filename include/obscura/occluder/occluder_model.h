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

#include <algorithm>
#include <cmath>
#include <cstdint>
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
inline double SilhouetteProbability(const OccluderModelOptions& model, int o, int g) {
  if (g == 0) return model.p_false_alarm;  // eq. (8): nothing, or an occluder, first
  return o == 0 ? model.p_detect : 0.5;    // eq. (9): dynamic first; both -> uniform
}

/// E(o, g) = Σ_S p(I | S) P_S(S | o, g) with p(I | S = 0) = 1 - m, p(I | S = 1) = m (eq. 6-9).
inline double SensorTerm(const OccluderModelOptions& model, int o, int g, double foreground_share) {
  const double s = SilhouetteProbability(model, o, g);
  return (1.0 - s) * (1.0 - foreground_share) + s * foreground_share;  // eq. (6)
}

/// p(G = 1 | O = o) for a component whose occlusion-free dynamic probability is p_dynamic
/// (eqs. 2-5, H marginalized): P_G for o = 0, (1 - P_c) P_G + P_c P_Go for o = 1.
inline double DynamicGivenOccluder(const OccluderModelOptions& model, int o, double p_dynamic) {
  if (o == 0) return p_dynamic;                                 // eqs. (3)-(4)
  return (1.0 - model.p_correlation) * p_dynamic +              // eq. (3), H = 0
         model.p_correlation * model.p_dynamic_given_occluder;  // eq. (5), H = 1
}

/// 𝒫_i^t(O, G) of eq. (11) for one view: the pixel likelihood with the front and back components
/// marginalized, given the state (o, g) of X itself. Visibility order X̂, X, X̌ (eq. 7).
double PerViewTerm(const OccluderModelOptions& model, const ViewObservation& view, int o, int g);

// --- inline definitions (hot path of the occluder update) ----------------------------------

/// All four 𝒫_i^t(o, g) at once: out[o][g].
inline void PerViewTerms(const OccluderModelOptions& model, const ViewObservation& view,
                         double out[2][2]) {
  const double m = view.foreground_share;
  const double po = model.p_occluder_prior;
  // Sensor terms E(o, g) (eqs. 6-9); E(0,0) = E(1,0) since both use P_fa.
  const double e_fa = SensorTerm(model, 0, 0, m);
  const double e_d = SensorTerm(model, 0, 1, m);
  const double e_half = SensorTerm(model, 1, 1, m);
  // q(o', g') = p(O' = o') p(G' = g' | O' = o') of a line component with dynamic probability P.
  auto rest = [&](double p_dyn) {  // Σ over (o', g') != (0, 0) of q(o', g') E(o', g')
    const double g1 = DynamicGivenOccluder(model, 1, p_dyn);
    return (1.0 - po) * p_dyn * e_d + po * (1.0 - g1) * e_fa + po * g1 * e_half;
  };
  const double q00_front = (1.0 - po) * (1.0 - view.p_front);
  const double rest_front = rest(view.p_front);
  // Behind X: reached only when X̂ and X are both empty (eq. 7).
  const double back = (1.0 - po) * (1.0 - view.p_back) * e_fa + rest(view.p_back);
  // Eq. (11): the front component first; if it is empty, X decides unless X is empty too.
  out[0][0] = q00_front * back + rest_front;
  out[1][0] = q00_front * e_fa + rest_front;
  out[0][1] = q00_front * e_d + rest_front;
  out[1][1] = q00_front * e_half + rest_front;
}

/// log F_t(1) - log F_t(0) of eq. (10) for one frame: F_t(O) = Σ_G p(G | O) Π_i 𝒫_i^t(O, G).
/// `p_dynamic` is P_G at X (occlusion-free dynamic probability of part A). Views that do not see
/// X are simply not passed.
inline double FrameEvidence(const OccluderModelOptions& model, double p_dynamic,
                            const ViewObservation* views, int num_views) {
  // F_t(O) = Σ_G p(G | O) Π_i 𝒫_i^t(O, G)   (eq. 10). Every 𝒫_i >= min(P_fa, 1 - P_d, 0.5) > 0
  // (a convex mix of sensor terms), so products over <= 32 views cannot underflow in double; the
  // logs are taken once per voxel.
  double prod[2][2] = {{1.0, 1.0}, {1.0, 1.0}};
  for (int i = 0; i < num_views; ++i) {
    double t[2][2];
    PerViewTerms(model, views[i], t);
    prod[0][0] *= t[0][0];
    prod[0][1] *= t[0][1];
    prod[1][0] *= t[1][0];
    prod[1][1] *= t[1][1];
  }
  const double g0 = DynamicGivenOccluder(model, 0, p_dynamic);
  const double g1 = DynamicGivenOccluder(model, 1, p_dynamic);
  const double f0 = (1.0 - g0) * prod[0][0] + g0 * prod[0][1];
  const double f1 = (1.0 - g1) * prod[1][0] + g1 * prod[1][1];
  return std::log(f1) - std::log(f0);
}

inline double FrameEvidence(const OccluderModelOptions& model, double p_dynamic,
                            const std::vector<ViewObservation>& views) {
  return FrameEvidence(model, p_dynamic, views.data(), static_cast<int>(views.size()));
}

/// The per-view contribution to reliability R (eq. 12): (1 - P_Ĝ) P_Ǧ, "X unobstructed and in
/// front of a dynamic object". (The printed eq. 12 repeats a hat; the text means front and back.)
inline double ReliabilityTerm(const ViewObservation& view) {
  return (1.0 - view.p_front) * view.p_back;
}

/// The per-view "see-through" term: (1 - P_Ĝ) P_Ǧ m, "X unobstructed, a dynamic object behind X,
/// and the pixel shows foreground": view i saw the object *through* X at this frame. In eq. (11)
/// with X̂ empty, X̌ dynamic and X empty of occluder, the first non-empty component is X̌ and the
/// pixel is explained by E(0, 1) (P_d, eq. 9); with O = 1 it is explained by E(1, 0) (P_fa,
/// eq. 8). (1 - P_Ĝ) P_Ǧ is the probability that the line reaches the object past an empty X̂
/// (the opportunity, eq. 12's term) and m = L_1 / (L_0 + L_1) the probability, under a flat
/// silhouette prior, that the pixel shows it: the product is the probability that the view saw
/// the object through X. A static occluder is never seen through, so, like the opportunity, the
/// map keeps the per-view maximum over frames (docs/occluder.md, "Reliability R").
inline double SeeThroughTerm(const ViewObservation& view) {
  return (1.0 - view.p_front) * view.p_back * std::clamp(view.foreground_share, 0.0, 1.0);
}

/// The fewest views that make a voxel inferable at all (OccluderIntegratorOptions::min_views
/// default): with fewer, eq. (10) is not evaluated.
constexpr int kInferableMinViews = 3;
/// Views below which a voxel's occlusion cue is never trusted: R divides by at least this many
/// observing views, so with fewer R <= n_obs / kReliabilityMinViews. One view's occlusion cue is
/// a whole segment of its line (every voxel between the camera and the vanished person gets it),
/// so X is localised only where the observing views' segments intersect; three observing views on
/// a ring are often neighbours whose segments meet in an elongated region around X. The floor is
/// therefore one confirming view above the inferable minimum (docs/occluder.md, "Reliability R":
/// on plaza, 77 % of the reliable voxels more than 3 voxels from any true occluder had exactly 3
/// observing views, against 8 % of those on a true occluder).
constexpr int kReliabilityMinViews = kInferableMinViews + 1;

/// Reliability R (eq. 12, Sect. 3.1.5) from the per-view maxima ρ_i = max_t (1 - P_Ĝ) P_Ǧ:
///
///     R = Σ_i min(1, ρ_i / P_d) / max(n_obs, kReliabilityMinViews),   n_obs = #{i : ρ_i > 0}.
///
/// Two departures from the printed 1/n Σ_i ρ_i, both about what "a view was able to contribute"
/// means (docs/occluder.md, "Reliability"): (1) a view's best observation is scaled by P_d, the
/// largest P_Ǧ a corroborated line can carry (q_-i <= P_d), so a fully corroborated, unobstructed
/// observation counts as 1 instead of capping every view at P_d; (2) the mean is over the views
/// that ever observed X unobstructed with something dynamic behind it, not over every camera that
/// sees X: a view whose line behind X never crosses the part of the volume where people walk
/// could never contribute, and should not count against X. The floor keeps the paper's intent
/// that a cue from an abnormally low number of views is not trusted: with fewer than 4 observing
/// views (the 3 that make X inferable plus one confirming view) R <= 3/4 < 0.8. Each ρ_i is a
/// per-view maximum, so R is exactly continuable and mergeable.
/// `view_max_q` holds round(255 ρ_i) for `num_views` views.
inline double ReliabilityFromViewMaxima(const uint8_t* view_max_q, int num_views, double p_detect) {
  double sum = 0;
  int observing = 0;
  for (int i = 0; i < num_views; ++i) {
    if (view_max_q[i] == 0) continue;
    ++observing;
    sum += std::min(1.0, view_max_q[i] / (255.0 * p_detect));
  }
  return sum / std::max(observing, kReliabilityMinViews);
}

/// R with the see-through maxima σ_i = max_t (1 - P_Ĝ) P_Ǧ m (SeeThroughTerm), the form the map
/// uses (format version 2):
///
///     R = Σ_i min(1, ρ_i / P_d) (1 - min(1, σ_i / P_d)) / max(n_obs, kReliabilityMinViews).
///
/// A view's best opportunity to observe the occlusion at X counts only as far as the view never
/// saw a dynamic object through X: a static occluder is never seen through, so a view that did
/// (σ_i ≈ P_d, the largest a corroborated line carries) says that X was free on its line in that
/// frame, and it no longer confirms X. σ_i is scaled by P_d like ρ_i; n_obs (views with ρ_i > 0)
/// and the floor are unchanged, so a seen-through view still counts in the denominator. σ_i <= ρ_i
/// per frame (m <= 1). With every σ_i = 0 (maps of format version 1) this is the form above.
/// `view_see_through_q` holds round(255 σ_i) (nullptr: all 0).
inline double ReliabilityFromViewMaxima(const uint8_t* view_max_q, const uint8_t* view_see_through_q,
                                        int num_views, double p_detect) {
  if (view_see_through_q == nullptr) return ReliabilityFromViewMaxima(view_max_q, num_views, p_detect);
  double sum = 0;
  int observing = 0;
  for (int i = 0; i < num_views; ++i) {
    if (view_max_q[i] == 0) continue;
    ++observing;
    const double opportunity = std::min(1.0, view_max_q[i] / (255.0 * p_detect));
    const double seen_through = std::min(1.0, view_see_through_q[i] / (255.0 * p_detect));
    sum += opportunity * (1.0 - seen_through);
  }
  return sum / std::max(observing, kReliabilityMinViews);
}

double Logit(double p);
double Sigmoid(double logit);

}  // namespace obscura
