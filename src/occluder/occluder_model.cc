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

double PerViewTerm(const OccluderModelOptions& model, const ViewObservation& view, int o, int g) {
  double terms[2][2];
  PerViewTerms(model, view, terms);
  return terms[o][g];
}

double Logit(double p) { return std::log(p) - std::log1p(-p); }
double Sigmoid(double logit) {
  return logit >= 0 ? 1.0 / (1.0 + std::exp(-logit)) : std::exp(logit) / (1.0 + std::exp(logit));
}

}  // namespace obscura
