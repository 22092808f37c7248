// SPDX-License-Identifier: Apache-2.0
/// @file resource_budget.cc
/// @brief The worst-case memory estimate and the budget check (see resource_budget.h).
#include "obscura/pipeline/resource_budget.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "obscura/core/error.h"
#include "obscura/occluder/occluder_map.h"

namespace obscura {
namespace {

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

std::string Gib(double bytes) {
  char buf[64];
  if (bytes >= 1024 * kGiB) std::snprintf(buf, sizeof(buf), "%.1f TiB", bytes / (1024 * kGiB));
  else std::snprintf(buf, sizeof(buf), "%.2f GiB", bytes / kGiB);
  return buf;
}

std::string Count(double n) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3g", n);
  return buf;
}

/// Grids per frame held in the worst case: p_object and label (p_unknown is empty with one label).
constexpr int kGridsPerFrame = 2;
/// Bytes per pixel, view and frame held: BGR image (3), evidence, share and log L_0 (3 x 4).
constexpr double kImageBytesPerPixel = 15.0;

}  // namespace

bool ResourceBudgetOptions::Check(std::string* error) const {
  if (!(std::isfinite(memory_budget_gib) && memory_budget_gib >= 0)) {
    *error = "memory_budget_gib must be >= 0 (0: the physical memory), got " + std::to_string(memory_budget_gib);
    return false;
  }
  if (!(std::isfinite(max_voxels) && max_voxels >= 0)) {
    *error = "max_voxels must be >= 0 (0: no voxel budget), got " + std::to_string(max_voxels);
    return false;
  }
  return true;
}

double LatticeVoxels(const VolumeSpec& volume) {
  double n = 1;
  for (int a = 0; a < 3; ++a) {
    const double lo = std::ceil(volume.min_m[a] / volume.voxel_size_m - 1e-9);
    const double hi = std::floor(volume.max_m[a] / volume.voxel_size_m + 1e-9);
    n *= std::max(0.0, hi - lo + 1);
  }
  return std::isfinite(n) ? n : HUGE_VAL;
}

ResourceEstimate EstimateResources(const Scene& scene, const ResourceJob& job) {
  ResourceEstimate e;
  e.lattice_voxels = LatticeVoxels(scene.volume);
  const int held = std::max(1, job.frames_held);
  e.hull_bytes = e.lattice_voxels * kHullBytesPerVoxel * kGridsPerFrame * (job.dense ? held : kSparseStoredFraction);
  if (job.occluder && job.occluder_resolution_m > 0) {
    VolumeSpec lattice = scene.volume;
    lattice.voxel_size_m = job.occluder_resolution_m;
    const double worst = LatticeVoxels(lattice) * OccluderMap::kBytesPerVoxel;
    e.occluder_bytes = job.occluder_max_map_mb > 0 ? std::min(worst, job.occluder_max_map_mb * 1024.0 * 1024.0) : worst;
  }
  double pixels = 0;
  for (const Camera& c : scene.cameras) pixels += static_cast<double>(c.image_width) * c.image_height;
  e.image_bytes = pixels * kImageBytesPerPixel * held;
  return e;
}

std::uint64_t PhysicalMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
}

void CheckResourceBudget(const Scene& scene, const ResourceJob& job, const ResourceBudgetOptions& budget) {
  const ResourceEstimate e = EstimateResources(scene, job);
  const VolumeSpec& v = scene.volume;
  const std::string where = scene.scene_file.string() + ": key 'voxel_size': " + std::to_string(v.voxel_size_m) +
                            " m over the volume gives " + Count(e.lattice_voxels) + " voxels";
  if (budget.max_voxels > 0 && e.lattice_voxels > budget.max_voxels)
    throw InputError(where + ", over the voxel budget of " + Count(budget.max_voxels) +
                     " (--max-voxels; 0 for none): use a larger voxel_size or a smaller volume");
  const double limit = budget.memory_budget_gib > 0 ? budget.memory_budget_gib * kGiB
                                                    : static_cast<double>(PhysicalMemoryBytes());
  if (limit > 0 && e.total_bytes() > limit)
    throw InputError(where + "; the job could need " + Gib(e.total_bytes()) + " (hull grids " + Gib(e.hull_bytes) +
                     ", occluder map " + Gib(e.occluder_bytes) + ", images " + Gib(e.image_bytes) +
                     "), over the memory budget of " + Gib(limit) +
                     (budget.memory_budget_gib > 0 ? std::string(" (--memory-budget)")
                                                   : std::string(" (the physical memory; --memory-budget GIB to change)")) +
                     ": use a larger voxel_size, a smaller volume, or fewer --frames-in-flight");
}

}  // namespace obscura
