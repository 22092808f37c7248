// SPDX-License-Identifier: Apache-2.0
/// @file label_grid.h
/// @brief The `label` grid of shared/spec/outputs.md: per voxel, the argmax label where the maximum
///        posterior is >= threshold (0.5) and is not the empty label.
///
/// Values: k for object label k (p_object[k - 1]), -1 for the unidentified label U, background 0
/// (inactive) elsewhere. Ties go to the lower object label, and objects before U. Since the
/// posteriors of ∅, 1..m and U sum to one, a label whose posterior is >= 0.5 is the argmax, so
/// "max posterior >= threshold among the non-empty labels" is the rule. Tiles of the inputs are
/// honoured (evaluated per voxel, then pruned back to tiles where uniform).
#pragma once

#include <openvdb/openvdb.h>

#include <vector>

namespace obscura {

/// Builds the label grid (name "label", background 0, the inputs' transform). `p_unknown` may be
/// null. All inputs must share one transform.
openvdb::FloatGrid::Ptr BuildLabelGrid(const std::vector<openvdb::FloatGrid::ConstPtr>& p_object,
                                       const openvdb::FloatGrid::ConstPtr& p_unknown,
                                       double threshold = 0.5);

}  // namespace obscura
