// SPDX-License-Identifier: Apache-2.0
/// @file truth_positions.h
/// @brief True ground-plane positions of the objects per frame, for the tracking error.
///
/// Read from the generator's gt/objects.json. `obscura synth` writes the per-frame layout
///   {"frames": [{"frame": f, "objects": [{"label": k, "ground": [x, y, ...],
///                                         "partly_in_volume": true, ...}]}]}
/// Also accepted (for other generators): a top-level array of such frames, and the per-object
///   {"objects": [{"label": k, "frames": [{"frame": f, "position": [x, y, ...]}, ...]}]}.
/// The position key may be ground, ground_position, ground_xy, position, xy, center, centre or
/// root; only x and y are used. An entry with "present", "partly_in_volume" or "inside_volume"
/// false is skipped (an object with no voxel in the volume has nothing to track). When no file or
/// no position is available, the evaluator falls back to the centroid of each object's gt voxels.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>

namespace obscura::eval {

struct TruthPositions {
  /// frame -> true label -> ground-plane position (x, y), metres.
  std::map<int, std::map<int, Eigen::Vector2d>> by_frame;
  /// frame -> true label -> whether the object is wholly inside the volume ("in_volume" of the
  /// per-frame layout), where the file says so (discovery metrics, discovery_score.h).
  std::map<int, std::map<int, bool>> wholly_inside;
  /// Where they came from: "objects.json" or "occupancy_centroid".
  std::string source;
  bool Has(int frame, int label) const;
};

/// Parses gt/objects.json. Throws InputError naming the file on malformed JSON; returns an empty
/// result (no positions) if the file holds none of the layouts above.
TruthPositions ReadObjectsJson(const std::filesystem::path& file);

}  // namespace obscura::eval
