// SPDX-License-Identifier: Apache-2.0
/// @file label_matching.h
/// @brief Matching predicted labels to true objects by voxel overlap, and counting id switches.
///
/// Predicted labels are arbitrary integers chosen by the reconstruction; the truth has its own.
/// They are matched one-to-one by maximising the total overlap (voxels where the predicted label
/// is p and the true label is t): the Hungarian algorithm (Kuhn-Munkres, O(n^2 m)) on the
/// rectangular overlap matrix. Pairs with zero overlap are never matched, so a label that never
/// touches an object stays unmatched. For tracking metrics the same assignment is solved per
/// frame, and CountIdSwitches counts how often those per-frame matches change identity.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace obscura::eval {

/// Result of a one-to-one assignment between the rows (predicted labels) and columns (true
/// objects) of an overlap matrix.
struct LabelAssignment {
  std::vector<int> column_of_row;  // -1: row unmatched
  std::vector<int> row_of_column;  // -1: column unmatched
  std::int64_t total_overlap = 0;  // sum of overlap over matched pairs
};

/// Maximum-total-overlap one-to-one assignment. `overlap[r][c]` >= 0; all rows must have the same
/// length. Pairs with overlap 0 are left unmatched.
/// Ties are broken deterministically.
LabelAssignment MaxOverlapAssignment(const std::vector<std::vector<std::int64_t>>& overlap);

/// One matched (predicted label, true label) pair of a frame.
struct LabelPair {
  int predicted = 0;
  int truth = 0;
};

struct IdSwitchCount {
  int total = 0;
  std::vector<int> per_frame;  // same length as the input
};

/// Counts identity switches over a sequence of per-frame matchings. A matched pair (p, t) in
/// frame f is one switch if p was last matched (in an earlier frame) to a true object other
/// than t, or t was last matched to a predicted label other than p. A pair counts at most once,
/// so a swap of two labels between two objects gives 2 switches (one per object), a re-labelled
/// object 1, and frames where a label or object is unmatched neither count nor reset its history.
IdSwitchCount CountIdSwitches(const std::vector<std::vector<LabelPair>>& matches_per_frame);

}  // namespace obscura::eval
