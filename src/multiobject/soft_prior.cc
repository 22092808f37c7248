// SPDX-License-Identifier: Apache-2.0
/// @file soft_prior.cc
/// @brief Cylindrical soft prior p(G) (Sect. 4.2).
#include "obscura/multiobject/soft_prior.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace obscura::multiobject {

bool SoftPriorOptions::Check(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(p_dynamic > 0 && p_dynamic < 1)) return fail("prior.p_dynamic must be in (0, 1)");
  if (!(p_dynamic_inside >= p_dynamic && p_dynamic_inside < 1))
    return fail("prior.p_dynamic_inside must be in [p_dynamic, 1)");
  if (!(radius_m >= 0)) return fail("prior.radius_m must be >= 0");
  if (!(sigma_m > 0)) return fail("prior.sigma_m must be > 0");
  if (!(floor_weight > 0 && peak_weight >= floor_weight))
    return fail("prior weights need 0 < floor_weight <= peak_weight");
  if (!(unlocalized_weight > 0 && unknown_weight > 0))
    return fail("prior.unlocalized_weight and prior.unknown_weight must be > 0");
  return true;
}

double CylinderProfile(double d, const SoftPriorOptions& o) {
  return d <= o.radius_m ? 1.0
                         : std::exp(-(d - o.radius_m) * (d - o.radius_m) / (2.0 * o.sigma_m * o.sigma_m));
}

double CylinderWeight(double d, const SoftPriorOptions& o) {
  return o.floor_weight + (o.peak_weight - o.floor_weight) * CylinderProfile(d, o);
}

LabelDistributions ComputeLabelPriors(const ActiveVoxels& active,
                                      const std::vector<ObjectPriorState>& objects,
                                      const SoftPriorOptions& o) {
  const int m = static_cast<int>(objects.size());
  const int L = m + 2;
  LabelDistributions prior;
  prior.Resize(active.size(), L);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, active.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      std::vector<double> w(L);
                      for (size_t v = r.begin(); v != r.end(); ++v) {
                        const Eigen::Vector2d xy = active.Center(v).head<2>();
                        double sum = 0, g_max = 0;
                        for (int k = 0; k < m; ++k) {
                          if (objects[k].localized) {
                            const double g = CylinderProfile((xy - objects[k].xy_m).norm(), o);
                            g_max = std::max(g_max, g);
                            w[k + 1] = o.floor_weight + (o.peak_weight - o.floor_weight) * g;
                          } else {
                            w[k + 1] = o.unlocalized_weight;
                          }
                          sum += w[k + 1];
                        }
                        const double p_dyn = o.p_dynamic + (o.p_dynamic_inside - o.p_dynamic) * g_max;
                        w[L - 1] = o.unknown_weight;
                        sum += w[L - 1];
                        float* row = prior.Row(v);
                        row[0] = static_cast<float>(1.0 - p_dyn);
                        for (int l = 1; l < L; ++l) row[l] = static_cast<float>(p_dyn * w[l] / sum);
                      }
                    });
  return prior;
}

}  // namespace obscura::multiobject
