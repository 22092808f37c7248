// SPDX-License-Identifier: Apache-2.0
/// @file plot_tracks.h
/// @brief Report plot: the ground-plane tracks of tracks.csv seen from above (Sect. 4.2), one
///        colour per label, inside the reconstruction volume's footprint.
///
/// How to read it: x right, y up, world metres, one scale for both axes; the dashed rectangle is
/// the volume's footprint. Each label's positions (rows `new` and `tracked`) are joined in frame
/// order; rows `lost` carry the last known position and are not drawn, so a label that leaves and
/// comes back shows a break. A ring marks where a label starts (its first row), a filled dot
/// where it ends, with the label's name next to it. Jumps between neighbouring tracks of two
/// colours are identity switches; short tracks that start far from the boundary are suspicious.
#pragma once

#include <string>
#include <vector>

#include "obscura/core/volume_spec.h"
#include "obscura/multiobject/tracks_csv.h"
#include "obscura/report/plot_canvas.h"

namespace obscura {

struct TrackPlotOptions {
  /// Longest side of the plot area, pixels (>= 64).
  int max_area_side_px = 640;
  bool Check(std::string* error) const;
};

/// Renders the plot over the volume's x-y footprint (or, for a volume of zero size, the tracks'
/// bounding box plus 0.5 m). Returns an empty PlotImage when no row is `new` or `tracked`.
PlotImage RenderTrackPlot(const std::vector<multiobject::TrackRecord>& tracks, const VolumeSpec& volume,
                          const TrackPlotOptions& options = {});

}  // namespace obscura
