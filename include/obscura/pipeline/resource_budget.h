// SPDX-License-Identifier: Apache-2.0
/// @file resource_budget.h
/// @brief Memory and voxel budget of `obscura reconstruct` (`--memory-budget`, `--max-voxels`):
///        a job whose worst case would exceed them is refused before anything is allocated.
///
/// The estimate bounds what the job's grids and images can take:
///   hull grids     lattice voxels x kHullBytesPerVoxel x grids per frame (p_object, label) x
///                  (dense: the frames held at once, frames in flight + report frames + 1;
///                  sparse: kSparseStoredFraction, the share of the lattice stored at once);
///   occluder map   its worst case, capped by occluder.map.max_map_mb (a larger map is coarsened
///                  to fit, occluder_map.h BudgetedResolution);
///   images         per view and frame held: the BGR image and three float maps per pixel.
/// The estimate is a bound of the grids and images, not of library overheads; it exists to refuse
/// the impossible (a voxel size that needs terabytes), not to predict the resident set.
#pragma once

#include <cstdint>
#include <string>

#include "obscura/core/scene.h"

namespace obscura {

struct ResourceBudgetOptions {
  /// `--memory-budget GIB`: largest worst-case estimate accepted, GiB. 0 (default): the physical
  /// memory of the machine (PhysicalMemoryBytes). Negative values are invalid.
  double memory_budget_gib = 0;
  /// `--max-voxels N`: largest finest lattice accepted (voxels). 0: no voxel budget. The default
  /// 2^32 (4.3 G voxels, >= 18 GiB per dense float grid) is far above every shipped dataset.
  double max_voxels = 4294967296.0;
  bool Check(std::string* error) const;
};

/// Bytes of one stored voxel of an OpenVDB float grid in a full leaf: 512 x 4 B values, the
/// 64 B value mask and the leaf header, over 512 voxels (the 2.2 kB leaf of docs/volume.md).
inline constexpr double kHullBytesPerVoxel = 4.3;
/// The sparse hull stores leaves only where the posterior is uncertain or occupied: measured 0.11
/// of the lattice on plaza, 0.17 on plaza with N(0, 0.5) evidence noise, 0.002 on courtyard
/// (docs/volume.md, grid MB / (lattice x 4.3 B)). The budget counts 0.25 over all frames held.
inline constexpr double kSparseStoredFraction = 0.25;

struct ResourceEstimate {
  double lattice_voxels = 0;  ///< finest-lattice voxels (a double: may exceed int64 for bad input)
  double hull_bytes = 0, occluder_bytes = 0, image_bytes = 0;
  double total_bytes() const { return hull_bytes + occluder_bytes + image_bytes; }
};

/// The frame-loop figures the estimate needs (from ReconstructOptions).
struct ResourceJob {
  int frames_held = 3;           ///< frames whose grids and images can be alive at once
  bool dense = false;            ///< HullOptions::dense: every finest voxel stored
  bool occluder = true;          ///< an occluder map is accumulated
  double occluder_resolution_m = 0.04;
  double occluder_max_map_mb = 1536;
};

/// The lattice size in double precision: safe for any voxel size (VolumeSpec::Dims is int).
double LatticeVoxels(const VolumeSpec& volume);
/// The worst-case estimate of `job` on `scene`.
ResourceEstimate EstimateResources(const Scene& scene, const ResourceJob& job);
/// Physical memory of this machine, bytes (sysconf); 0 if unknown.
std::uint64_t PhysicalMemoryBytes();
/// Throws InputError naming the scene file, the estimate and the option to change when the job
/// exceeds `budget` (the voxel budget first, then the memory budget).
void CheckResourceBudget(const Scene& scene, const ResourceJob& job, const ResourceBudgetOptions& budget);

}  // namespace obscura
