// SPDX-License-Identifier: Apache-2.0
/// @file occluder_voxel_prior.cc
/// @brief The Sect. 3.1.6 factor at the voxel itself (see the header).
#include "occluder_voxel_prior.h"

#include <algorithm>
#include <cmath>

namespace obscura {
namespace {

double LogitOf(double p) { return std::log(p) - std::log1p(-p); }

double LogAddExp(double a, double b) {
  if (a == -INFINITY) return b;
  if (b == -INFINITY) return a;
  const double m = std::max(a, b);
  return m + std::log1p(std::exp(-std::abs(a - b)));
}

/// First and last dynamic-lattice index whose centre i * h_d lies in [lo, hi).
void CentresIn(double lo_m, double hi_m, double h_d, int* first, int* last) {
  *first = static_cast<int>(std::ceil(lo_m / h_d - 1e-9));
  *last = static_cast<int>(std::ceil(hi_m / h_d - 1e-9)) - 1;
}

}  // namespace

double OccluderVoxelPosteriorLogit(double logit_hull, double p_occluder, double p_object_prior,
                                   double p_dynamic_given_occluder) {
  const double p_o = std::clamp(p_occluder, 0.0, 1.0);
  const double pi = p_object_prior, p_go = p_dynamic_given_occluder;
  if (p_o <= 0) return logit_hull;
  // log r = logit p_hull - logit π: the views' likelihood ratio.
  const double log_r = logit_hull - LogitOf(pi);
  const double log_num = LogAddExp(std::log(p_o) + std::log(p_go),
                                   p_o < 1 ? std::log1p(-p_o) + std::log(pi) + log_r : -INFINITY);
  const double log_den = std::log(p_o * (1 - p_go) + (1 - p_o) * (1 - pi));
  return log_num - log_den;
}

OccluderVoxelPriorSummary ApplyOccluderVoxelPrior(const OccluderMap& map, const OcclusionPriorOptions& options,
                                                  double p_object_prior, double p_min_stored,
                                                  openvdb::FloatGrid* p_object) {
  OccluderVoxelPriorSummary summary;
  const double h_m = map.resolution_m();
  const double h_d = p_object->voxelSize()[0];
  auto acc = p_object->getAccessor();
  const float background = p_object->background();
  map.ForEachVoxel([&](const Eigen::Vector3i& m, const OccluderVoxelState& s) {
    if (!(s.reliability > options.reliability_min) || s.p_occluder < options.p_occluder_min) return;
    ++summary.map_voxels;
    // The p(O) that BuildViewOcclusion splats: with soft_reliability weighted by how far R is past the cut.
    const double w = options.soft_reliability && options.reliability_min < 1
                         ? std::min(1.0, (s.reliability - options.reliability_min) / (1.0 - options.reliability_min))
                         : 1.0;
    const double p_occluder = s.p_occluder * w;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) CentresIn((m[a] - 0.5) * h_m, (m[a] + 0.5) * h_m, h_d, &lo[a], &hi[a]);
    for (int i = lo[0]; i <= hi[0]; ++i)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int k = lo[2]; k <= hi[2]; ++k) {
          const openvdb::Coord ijk(i, j, k);
          float p;
          if (!acc.probeValue(ijk, p)) continue;  // background: below p_min_stored already
          const double p_c = std::clamp(static_cast<double>(p), 1e-7, 1 - 1e-7);
          const double logit =
              OccluderVoxelPosteriorLogit(LogitOf(p_c), p_occluder, p_object_prior, options.p_dynamic_given_occluder);
          const double p_new = 1 / (1 + std::exp(-logit));
          if (!(p_new < p)) continue;
          ++summary.voxels_changed;
          if (p_new < p_min_stored) {
            acc.setValueOff(ijk, background);
            ++summary.voxels_cleared;
          } else {
            acc.setValueOn(ijk, static_cast<float>(p_new));
          }
        }
  });
  return summary;
}

}  // namespace obscura
