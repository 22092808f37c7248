// SPDX-License-Identifier: Apache-2.0
/// @file plot_occluder_volume.h
/// @brief Report plot: occluder volume over time, raw (p(O) >= 0.5) and reliable (also R > 0.8),
///        as in the paper's Fig. 9(c).
///
/// How to read it: the raw volume rises early (a voxel in front of an occlusion event looks like
/// an occluder until other views show that it is not, Sect. 3.1.5) and falls back as evidence
/// accumulates; the reliable volume grows in jolts when a person passes behind an occluder and
/// converges towards the occluder's visible part. Plateaus mean no new occlusion events.
#pragma once

#include <vector>

#include "obscura/occluder/occluder_volume_sample.h"
#include "obscura/report/plot_canvas.h"

namespace obscura {

/// Renders the two curves over frame number. Returns an empty PlotImage for no samples.
PlotImage RenderOccluderVolumePlot(const std::vector<OccluderVolumeSample>& samples);

}  // namespace obscura
