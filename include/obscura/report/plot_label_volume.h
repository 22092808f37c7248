// SPDX-License-Identifier: Apache-2.0
/// @file plot_label_volume.h
/// @brief Report plot: per-label volume over time (the paper's Fig. 14), from the tracks.csv rows
///        and, where given, the volume of the unidentified label U.
///
/// How to read it: each object label is one curve in its report colour (plot_canvas.h LabelColor);
/// U is grey. A person entering raises U first; when discovery creates a label (Sect. 4.3) U
/// drops and the new label's curve starts (a dot marks its `new` frame). A label whose volume
/// falls to about zero has left the volume (rows `lost`); it keeps its colour when it returns.
/// A label whose volume is far below a person's (0.05-0.1 m^3) over many frames is a ghost.
#pragma once

#include <vector>

#include "obscura/multiobject/tracks_csv.h"
#include "obscura/multiobject/volume_sample.h"
#include "obscura/report/plot_canvas.h"

namespace obscura {

/// One curve per label of `tracks` (all states; their volume_m3 as written), plus U when
/// `unknown_volume` is not empty. Returns an empty PlotImage when both are empty.
PlotImage RenderLabelVolumePlot(const std::vector<multiobject::TrackRecord>& tracks,
                                const std::vector<VolumeSample>& unknown_volume);

}  // namespace obscura
