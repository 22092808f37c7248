// SPDX-License-Identifier: Apache-2.0
/// @file unoccluded_views.h
/// @brief Private to the pipeline: the hull's "seen by at least min_views views" rule
///        (HullOptions::min_views) with the known occluders: a view whose ray to X passes a
///        reliable occluder does not see X.
///
/// The occluder-aware hull (Sect. 3.1.6, view_occlusion.h) silences a view behind a known
/// occluder: its term becomes log(p + (1 - p) e^E), about 0 for p(Ô) -> 1. Under consistent or
/// robust fusion a silenced view raises no objection, so a voxel that only one view still sees
/// keeps that one view's verdict, and space behind an occluder that a single unoccluded view sees
/// through a person's silhouette becomes a ghost cone. A single view cannot triangulate anything
/// (that is why the hull leaves voxels seen by fewer than min_views views empty); hidden views
/// count as not seeing. With the voxel's own occluder factor (occluder_voxel_prior.h) it takes
/// plaza, with the true occluder as a perfect map and the true visible silhouettes as masks, from
/// 0.084 to 0.811 foreground IoU (docs/occluder.md, "What the pipeline adds after the hull").
#pragma once

#include <openvdb/openvdb.h>

#include <vector>

#include "obscura/appearance/view_miss_estimation.h"
#include "obscura/core/camera.h"
#include "obscura/volume/view_occlusion.h"

namespace obscura {

// A view is hidden at X when X lies behind the front occluder of its pixel (camera depth greater
// than front_depth_m) and that occluder's p(Ô) is at least kHiddenViewMinPFront
// (appearance/view_miss_estimation.h: the view-miss estimate uses the same rule).

/// Clears (to background 0, inactive) every stored voxel of `p_object` seen unoccluded by fewer
/// than `min_views` views: in front of the camera, inside its image, and not hidden by
/// `occlusion[i]` (an Empty() entry hides nothing). Returns the voxels cleared. min_views <= 0,
/// an empty `occlusion` or one whose entries are all Empty() leave the grid unchanged (the hull
/// applied the rule without occluders already).
long RestrictToUnoccludedViews(const std::vector<Camera>& cameras, const std::vector<ViewOcclusion>& occlusion,
                               int min_views, openvdb::FloatGrid* p_object);

}  // namespace obscura
