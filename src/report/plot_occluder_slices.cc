// SPDX-License-Identifier: Apache-2.0
/// @file plot_occluder_slices.cc
/// @brief Top and side views of the occluder map's p(O), reliability-masked (see plot_occluder_slices.h).
#include "obscura/report/plot_occluder_slices.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "obscura/core/options_error.h"

namespace obscura {
namespace {

constexpr int kColormap = cv::COLORMAP_JET;

/// Per-cell state of a view; ordered so that a larger Rank() is more informative.
struct Cell {
  float best_reliable_p = -1.f;  ///< max p(O) over reliable voxels, -1 if none
  bool evidence = false;         ///< some voxel of the column received evidence
  float Rank() const { return best_reliable_p >= 0 ? 2.f + best_reliable_p : (evidence ? 1.f : 0.f); }
};

struct IndexBox {
  Eigen::Vector3i lo, hi;  // inclusive
  bool Contains(const Eigen::Vector3i& ijk) const {
    return (ijk.array() >= lo.array()).all() && (ijk.array() <= hi.array()).all();
  }
};

IndexBox VolumeIndexBox(const OccluderMap& map, const VolumeSpec& volume) {
  const double res = map.resolution_m();
  IndexBox box;
  if (volume.VolumeM3() > 0) {
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = static_cast<int>(std::ceil(volume.min_m[a] / res - 1e-9));
      box.hi[a] = static_cast<int>(std::floor(volume.max_m[a] / res + 1e-9));
    }
    return box;
  }
  box.lo.setConstant(INT_MAX);
  box.hi.setConstant(INT_MIN);
  map.ForEachVoxel([&](const Eigen::Vector3i& ijk, const OccluderVoxelState&) {
    box.lo = box.lo.cwiseMin(ijk);
    box.hi = box.hi.cwiseMax(ijk);
  });
  return box;
}

}  // namespace

bool OccluderSliceOptions::Check(std::string* error) const {
  if (!(reliability_min >= 0 && reliability_min <= 1)) {
    *error = "reliability_min must be in [0, 1], got " + std::to_string(reliability_min);
    return false;
  }
  if (max_area_side_px < 64) {
    *error = "max_area_side_px must be >= 64, got " + std::to_string(max_area_side_px);
    return false;
  }
  if (top_slice_height_m && !std::isfinite(*top_slice_height_m)) {
    *error = "top_slice_height_m must be finite";
    return false;
  }
  return true;
}

PlotImage RenderOccluderSlice(const OccluderMap& map, const VolumeSpec& volume, OccluderSliceView view,
                              const OccluderSliceOptions& options) {
  CheckOptions(options, "occluder slice plot");
  const double res = map.resolution_m();
  const IndexBox box = VolumeIndexBox(map, volume);
  if ((box.hi.array() < box.lo.array()).any()) return {};
  // Plot axes: u = x always; v = y (top) or z (side). `d` is the axis reduced by the max.
  const int au = 0, av = view == OccluderSliceView::kTop ? 1 : 2;
  const int nu = box.hi[au] - box.lo[au] + 1, nv = box.hi[av] - box.lo[av] + 1;
  const bool slice = view == OccluderSliceView::kTop && options.top_slice_height_m.has_value();
  const int k_slice = slice ? static_cast<int>(std::lround(*options.top_slice_height_m / res)) : 0;

  std::vector<Cell> cells(static_cast<size_t>(nu) * nv);
  bool any = false;
  map.ForEachVoxel([&](const Eigen::Vector3i& ijk, const OccluderVoxelState& s) {
    if (!box.Contains(ijk)) return;
    any = true;  // a slice through empty space is still drawn (all unknown)
    if (slice && ijk.z() != k_slice) return;
    Cell& c = cells[static_cast<size_t>(ijk[av] - box.lo[av]) * nu + (ijk[au] - box.lo[au])];
    c.evidence = true;
    if (s.reliability > options.reliability_min)  // eq. (12), Sect. 5.1.1
      c.best_reliable_p = std::max(c.best_reliable_p, static_cast<float>(s.p_occluder));
  });
  if (!any) return {};

  // Canvas: the area's longest side is max_area_side_px; room on the right for bar and legend.
  const double u_min = (box.lo[au] - 0.5) * res, u_max = (box.hi[au] + 0.5) * res;
  const double v_min = (box.lo[av] - 0.5) * res, v_max = (box.hi[av] + 0.5) * res;
  const double px_per_m = options.max_area_side_px / std::max(u_max - u_min, v_max - v_min);
  PlotLayout layout;
  layout.equal_aspect = true;
  layout.margin_right = 215;
  const int area_w = std::max(16, static_cast<int>(std::lround((u_max - u_min) * px_per_m)));
  const int area_h = std::max(16, static_cast<int>(std::lround((v_max - v_min) * px_per_m)));
  layout.canvas = cv::Size(area_w + layout.margin_left + layout.margin_right,
                           std::max(area_h, 150) + layout.margin_top + layout.margin_bottom);
  PlotImage plot = NewPlot(layout, u_min, u_max, v_min, v_max);
  const cv::Rect a = plot.axes.area;

  for (int r = 0; r < a.height; ++r) {
    // Rows from the top: cell rows from v = nv - 1 down.
    const int t0 = static_cast<int>(static_cast<int64_t>(r) * nv / a.height);
    const int t1 = std::max(t0 + 1, static_cast<int>((static_cast<int64_t>(r + 1) * nv + a.height - 1) / a.height));
    cv::Vec3b* row = plot.image.ptr<cv::Vec3b>(a.y + r);
    for (int col = 0; col < a.width; ++col) {
      // Cells that overlap the pixel (ceil at the upper end, so none is skipped).
      const int c0 = static_cast<int>(static_cast<int64_t>(col) * nu / a.width);
      const int c1 = std::max(c0 + 1, static_cast<int>((static_cast<int64_t>(col + 1) * nu + a.width - 1) / a.width));
      Cell best;
      for (int t = t0; t < t1 && t < nv; ++t)
        for (int u = c0; u < c1 && u < nu; ++u) {
          const Cell& c = cells[static_cast<size_t>(nv - 1 - t) * nu + u];
          if (c.Rank() > best.Rank()) best = c;
        }
      cv::Vec3b color;
      if (best.best_reliable_p >= 0) {
        color = ColormapColor(kColormap, best.best_reliable_p, 0.0, 1.0);
      } else {
        const cv::Scalar& g = best.evidence ? plot_colors::kUnreliable : plot_colors::kNoEvidence;
        color = cv::Vec3b(static_cast<uint8_t>(g[0]), static_cast<uint8_t>(g[1]), static_cast<uint8_t>(g[2]));
      }
      row[a.x + col] = color;
    }
  }

  char title[160];
  if (view == OccluderSliceView::kSide) {
    std::snprintf(title, sizeof(title), "Occluder p(O), side view (max over y), %.0f cm voxels", res * 100);
  } else if (slice) {
    std::snprintf(title, sizeof(title), "Occluder p(O), top view (slice z = %.2f m), %.0f cm voxels", k_slice * res,
                  res * 100);
  } else {
    std::snprintf(title, sizeof(title), "Occluder p(O), top view (max over z), %.0f cm voxels", res * 100);
  }
  DrawAxes(plot.image, plot.axes, "x (m)", view == OccluderSliceView::kTop ? "y (m)" : "z (m)", title, false);
  const int bar_h = std::min(a.height, 220);
  DrawColorBar(plot.image, cv::Rect(a.x + a.width + 20, a.y + 18, 16, std::max(40, bar_h - 18)), kColormap, 0.0,
               1.0, "p(O)");
  char unreliable[64];
  std::snprintf(unreliable, sizeof(unreliable), "R <= %.2f", options.reliability_min);
  DrawLegend(plot.image, {a.x + a.width + 75, a.y},
             {{unreliable, plot_colors::kUnreliable}, {"no evidence", plot_colors::kNoEvidence}}, false);
  return plot;
}

}  // namespace obscura
