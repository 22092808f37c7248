// SPDX-License-Identifier: Apache-2.0
/// @file coverage.h
/// @brief How much of the reconstruction volume the cameras see.
///
/// A voxel is "seen" by a camera when its centre is in front of the camera and projects inside the
/// image. Occluder inference needs at least 3 views of a voxel (method part B), so the >= 3 fraction
/// tells whether a scene can support it. Computed on a regular subsample of the lattice.
#pragma once

#include <string>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"

namespace obscura {

struct CoverageOptions {
  /// Samples per axis at most (the lattice is subsampled evenly); 64^3 ≈ 262k projections per camera.
  int max_samples_per_axis = 64;
};

struct CoverageSummary {
  std::vector<double> fraction_seen_by_camera;  // one per camera, in [0, 1]
  double fraction_seen_by_at_least_2 = 0;
  double fraction_seen_by_at_least_3 = 0;
  double fraction_seen_by_all = 0;
  long samples = 0;
};

CoverageSummary ComputeCoverage(const std::vector<Camera>& cameras, const VolumeSpec& volume,
                                const CoverageOptions& options = {});

/// Throws InputError starting with `where` (the calibration file) and naming the camera when a camera sees none of the volume's
/// samples (ComputeCoverage): it faces away (every corner behind it) or looks past the volume. Such
/// a camera contributes nothing and almost always means a wrong calibration or volume.
void CheckEveryCameraSeesTheVolume(const std::vector<Camera>& cameras, const VolumeSpec& volume,
                                   const std::string& where);

}  // namespace obscura
