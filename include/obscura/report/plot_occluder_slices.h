// SPDX-License-Identifier: Apache-2.0
/// @file plot_occluder_slices.h
/// @brief Report plot: the occluder map's p(O) (eq. 10) seen from above and from the side, with
///        unreliable voxels masked (the paper's Figs. 8 and 9(b)).
///
/// Design. The map (occluder_map.h) is resampled on its own lattice over the reconstruction
/// volume: one cell per occluder voxel column (top view: (i, j), side view: (i, k)). A cell shows
///   - the maximum p(O) over the column's *reliable* voxels (R > reliability_min, eq. 12,
///     Sect. 5.1.1: 0.8), through the jet colour map (blue 0 ... red 1), where it has any;
///   - mid grey where the column's voxels received evidence but none is reliable (masked);
///   - light grey where no voxel of the column received evidence (unknown space, prior P_o).
/// The top view is the maximum over z, or the horizontal slice through one height when
/// `top_slice_height_m` is set; the side view is the maximum over y (the x-z plane). Where a plot
/// pixel covers several cells (large volumes), the most informative one wins (reliable > masked >
/// unknown, then the highest p), so a thin occluder never disappears. Axes are in world metres,
/// with one scale for both axes.
#pragma once

#include <optional>
#include <string>

#include "obscura/core/volume_spec.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/report/plot_canvas.h"

namespace obscura {

enum class OccluderSliceView {
  kTop,   ///< x right, y up: max over z (or the slice at top_slice_height_m)
  kSide,  ///< x right, z up: max over y
};

struct OccluderSliceOptions {
  /// Top view: the horizontal slice through this height (world metres) instead of the max over z.
  std::optional<double> top_slice_height_m;
  /// R > reliability_min counts as reliable (Sect. 5.1.1 of the paper: 0.8).
  double reliability_min = 0.8;
  /// Longest side of the plot area, pixels (>= 64).
  int max_area_side_px = 640;
  bool Check(std::string* error) const;
};

/// Renders one view. Returns an empty PlotImage when the map has no voxel with evidence inside
/// the volume (nothing to show); a slice through a height without evidence is drawn (all
/// unknown). A volume of zero size means "the map's own bounding box".
PlotImage RenderOccluderSlice(const OccluderMap& map, const VolumeSpec& volume, OccluderSliceView view,
                              const OccluderSliceOptions& options);

}  // namespace obscura
