// SPDX-License-Identifier: Apache-2.0
/// @file localization.cc
/// @brief Column maxima, sliding-window box sums and window centroids (Sect. 4.2).
#include "obscura/multiobject/localization.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace obscura::multiobject {

bool LocalizationOptions::Check(std::string* error) const {
  if (!(window_m > 0)) {
    if (error) *error = "localization.window_m must be > 0";
    return false;
  }
  if (!(p_label > 0 && p_label <= 1)) {
    if (error) *error = "localization.p_label must be in (0, 1]";
    return false;
  }
  if (!(min_volume_m3 >= 0)) {
    if (error) *error = "localization.min_volume_m3 must be >= 0";
    return false;
  }
  return true;
}

namespace {
bool IsLabel(const float* row, int L, int k, double p_label) {
  if (row[k] < p_label) return false;
  for (int l = 0; l < L; ++l)
    if (row[l] > row[k]) return false;
  return true;
}
}  // namespace

namespace {
GroundPlaneMap GroundMap(const ActiveVoxels& active, const LabelDistributions& p, int label_index,
                         bool column_sum) {
  GroundPlaneMap map;
  map.voxel_size_m = active.voxel_size_m;
  if (active.size() == 0) return map;
  Eigen::Vector2i lo(std::numeric_limits<int>::max(), std::numeric_limits<int>::max());
  Eigen::Vector2i hi(std::numeric_limits<int>::min(), std::numeric_limits<int>::min());
  for (const auto& c : active.ijk) {
    lo = lo.cwiseMin(c.head<2>());
    hi = hi.cwiseMax(c.head<2>());
  }
  map.index_min = lo;
  map.width = hi.x() - lo.x() + 1;
  map.height = hi.y() - lo.y() + 1;
  map.value.assign(static_cast<size_t>(map.width) * map.height, 0.f);
  for (size_t v = 0; v < active.size(); ++v) {
    float& m = map.value[(active.ijk[v].y() - lo.y()) * map.width + (active.ijk[v].x() - lo.x())];
    const float pk = p.Row(v)[label_index];
    m = column_sum ? m + pk : std::max(m, pk);  // sum or max over the vertical column
  }
  return map;
}
}  // namespace

GroundPlaneMap ComputeGroundPlaneMap(const ActiveVoxels& active, const LabelDistributions& p,
                                     int label_index) {
  return GroundMap(active, p, label_index, false);
}

GroundPlaneMap ComputeGroundPlaneVolumeMap(const ActiveVoxels& active, const LabelDistributions& p,
                                           int label_index) {
  return GroundMap(active, p, label_index, true);
}

double LabelVolumeM3(const ActiveVoxels& active, const LabelDistributions& p, int label_index,
                     double p_label) {
  size_t count = 0;
  for (size_t v = 0; v < active.size(); ++v) count += IsLabel(p.Row(v), p.num_labels, label_index, p_label);
  return count * std::pow(active.voxel_size_m, 3);
}

Localization LocalizeLabel(const ActiveVoxels& active, const LabelDistributions& p, int label_index,
                           const LocalizationOptions& options) {
  Localization out;
  out.volume_m3 = LabelVolumeM3(active, p, label_index, options.p_label);
  out.present = out.volume_m3 >= options.min_volume_m3 && out.volume_m3 > 0;
  const GroundPlaneMap map = GroundMap(active, p, label_index, options.column_sum);
  if (map.width == 0) return out;
  const int W = map.width, H = map.height;
  // Integral image of the column maxima.
  std::vector<double> S(static_cast<size_t>(W + 1) * (H + 1), 0.0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      S[(y + 1) * (W + 1) + x + 1] = map.value[y * W + x] + S[y * (W + 1) + x + 1] +
                                     S[(y + 1) * (W + 1) + x] - S[y * (W + 1) + x];
  const int w = std::max(1, static_cast<int>(std::lround(options.window_m / active.voxel_size_m)));
  auto box = [&](int x0, int y0) {  // window [x0, x0 + w) x [y0, y0 + w), clipped
    const int x1 = std::min(W, x0 + w), y1 = std::min(H, y0 + w);
    x0 = std::max(0, x0);
    y0 = std::max(0, y0);
    return S[y1 * (W + 1) + x1] - S[y0 * (W + 1) + x1] - S[y1 * (W + 1) + x0] + S[y0 * (W + 1) + x0];
  };
  double best = -1;
  int bx = 0, by = 0;
  for (int y0 = -w + 1; y0 < H; ++y0)
    for (int x0 = -w + 1; x0 < W; ++x0) {
      const double s = box(x0, y0);
      if (s > best) {
        best = s;
        bx = x0;
        by = y0;
      }
    }
  out.window_sum = best;
  if (best <= 0) return out;
  double sx = 0, sy = 0, sw = 0;
  for (int y = std::max(0, by); y < std::min(H, by + w); ++y)
    for (int x = std::max(0, bx); x < std::min(W, bx + w); ++x) {
      const double m = map.value[y * W + x];
      sx += m * (x + map.index_min.x());
      sy += m * (y + map.index_min.y());
      sw += m;
    }
  out.xy_m = Eigen::Vector2d(sx / sw, sy / sw) * active.voxel_size_m;
  double sz = 0;
  size_t nz = 0;
  for (size_t v = 0; v < active.size(); ++v) {
    const int x = active.ijk[v].x() - map.index_min.x(), y = active.ijk[v].y() - map.index_min.y();
    if (x < bx || x >= bx + w || y < by || y >= by + w) continue;
    if (!IsLabel(p.Row(v), p.num_labels, label_index, options.p_label)) continue;
    sz += active.ijk[v].z() * active.voxel_size_m;
    ++nz;
  }
  out.z_m = nz ? sz / nz : 0.0;
  return out;
}

}  // namespace obscura::multiobject
