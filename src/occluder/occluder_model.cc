// SPDX-License-Identifier: Apache-2.0
/// @file occluder_model.cc
/// @brief Closed forms of eqs. (2)-(11) (Guan et al. 2010, Sect. 3.1). The brute-force
///        marginalization over all viewing-line states is in tests/occluder/occluder_model_test.cc.
#include "obscura/occluder/occluder_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace obscura {
namespace {

bool InOpenUnit(double v) { return std::isfinite(v) && v > 0.0 && v < 1.0; }

}  // namespace

bool OccluderModelOptions::Check(std::string* error) const {
  std::ostringstream msg;
  if (!InOpenUnit(p_occluder_prior)) msg << "p_occluder_prior must be in (0, 1); ";
  if (!InOpenUnit(p_detect)) msg << "p_detect must be in (0, 1); ";
  if (!InOpenUnit(p_false_alarm)) msg << "p_false_alarm must be in (0, 1); ";
  if (!(p_correlation >= 0.0 && p_correlation <= 1.0)) msg << "p_correlation must be in [0, 1]; ";
  if (!InOpenUnit(p_dynamic_given_occluder)) msg << "p_dynamic_given_occluder must be in (0, 1); ";
  if (InOpenUnit(p_detect) && InOpenUnit(p_false_alarm) && p_detect <= p_false_alarm)
    msg << "p_detect must exceed p_false_alarm; ";
  if (error) *error = msg.str();
  return msg.str().empty();
}

double SilhouetteProbability(const OccluderModelOptions& model, int o, int g) {
  if (g == 0) return model.p_false_alarm;        // eq. (8): nothing, or an occluder, first
  return o == 0 ? model.p_detect : 0.5;          // eq. (9): dynamic first; both -> uniform
}

double SensorTerm(const OccluderModelOptions& model, int o, int g, double m) {
  const double s = SilhouetteProbability(model, o, g);
  return (1.0 - s) * (1.0 - m) + s * m;  // eq. (6): Σ_S p(I | S, B) P_S(S | o, g)
}

double DynamicGivenOccluder(const OccluderModelOptions& model, int o, double p_dynamic) {
  if (o == 0) return p_dynamic;                                  // eqs. (3)-(4)
  return (1.0 - model.p_correlation) * p_dynamic +               // eq. (3), H = 0
         model.p_correlation * model.p_dynamic_given_occluder;   // eq. (5), H = 1
}

void PerViewTerms(const OccluderModelOptions& model, const ViewObservation& view, double out[2][2]) {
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

double PerViewTerm(const OccluderModelOptions& model, const ViewObservation& view, int o, int g) {
  double terms[2][2];
  PerViewTerms(model, view, terms);
  return terms[o][g];
}

double FrameEvidence(const OccluderModelOptions& model, double p_dynamic,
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

double Logit(double p) { return std::log(p) - std::log1p(-p); }
double Sigmoid(double logit) {
  return logit >= 0 ? 1.0 / (1.0 + std::exp(-logit)) : std::exp(logit) / (1.0 + std::exp(logit));
}

}  // namespace obscura
