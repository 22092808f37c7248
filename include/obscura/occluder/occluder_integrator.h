// SPDX-License-Identifier: Apache-2.0
/// @file occluder_integrator.h
/// @brief One frame of static-occluder inference (Sect. 3.1, eqs. 1-12) into an OccluderMap.
///
/// Design: the occluder lattice is the reconstruction volume at the map's resolution. Per frame:
///  1. the dynamic posterior p(G) (a FloatGrid at any resolution, e.g. the probabilistic hull of
///     method part A) is max-pooled onto the occluder lattice (P_G of every occluder voxel);
///  2. per view, the pooled cells with p >= p_dynamic_min are splatted once into a
///     ViewDepthBuffer (max-projection with depth; never a ray march per voxel);
///  3. every voxel seen by >= min_views cameras is projected into each view (incrementally along
///     lattice rows) and reads P_Ĝ, P_Ǧ and the foreground share m at its pixel; a voxel gets
///     evidence only if something dynamic is on at least one of its viewing lines or at X
///     (otherwise eq. 10 carries no information about O and we add exactly nothing);
///  4. evidence log F_t(1) - log F_t(0) (eq. 10) and the per-view reliability terms (eq. 12) are
///     computed in parallel into reusable dense buffers, then added to the OctoMap tree serially
///     in lattice order (deterministic; consecutive voxels share the tree path).
/// "In front of X" / "behind X" exclude a band of half an occluder voxel around X's depth.
/// All scratch memory is allocated once per lattice and reused, so memory stays flat over time.
#pragma once

#include <openvdb/openvdb.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/core/volume_spec.h"
#include "obscura/occluder/occluder_map.h"

namespace obscura {

struct OccluderIntegratorOptions {
  /// Dynamic cells with p(G) below this are treated as empty (the hull stores p < 0.01 as 0).
  double p_dynamic_min = 0.01;
  /// Voxels seen by fewer cameras are not inferable and never receive evidence (the paper's
  /// minimum: two views for the dynamic shape plus one occluded view, Sect. 6).
  int min_views = 3;
  /// Use TBB (false: serial; the result is identical either way).
  bool threaded = true;
  bool Check(std::string* error) const;
};

struct OccluderUpdateSummary {
  int frame = -1;
  long lattice_voxels = 0;     ///< occluder voxels in the volume
  long inferable_voxels = 0;   ///< seen by >= min_views cameras
  long dynamic_cells = 0;      ///< pooled cells with p >= p_dynamic_min
  long splat_entries = 0;      ///< pixel entries rasterized over all views
  long voxels_updated = 0;     ///< voxels that received evidence
  double seconds_pool = 0, seconds_buffers = 0, seconds_evidence = 0, seconds_tree = 0,
         seconds_total = 0;
  std::string message = "OccluderIntegrator::Integrate was not called.";
};

class OccluderIntegrator {
 public:
  /// `volume` gives the bounds (min_m, max_m); its voxel_size_m is ignored and replaced by
  /// `resolution_m` (the map's). Throws InputError if the lattice exceeds OctoMap's key range or
  /// the options are invalid.
  OccluderIntegrator(std::vector<Camera> cameras, const VolumeSpec& volume, double resolution_m,
                     const OccluderIntegratorOptions& options = {});
  ~OccluderIntegrator();

  /// Accumulates frame `frame` into `map`. `p_object`: p(G = 1 | I) (any voxel size, cell-centred
  /// lattice of shared/spec/outputs.md); `foreground_share[i]`: CV_32FC1 map of view i (see
  /// foreground_share.h). Throws InputError (naming camera and frame) on a wrong map size or
  /// type, a map of another rig or resolution, or a frame already in the map; the map is left
  /// untouched then.
  OccluderUpdateSummary Integrate(const openvdb::FloatGrid& p_object,
                                  const std::vector<cv::Mat>& foreground_share, int frame,
                                  OccluderMap* map);
  /// Same, from P_G already on the occluder lattice (dense, index = Index(ijk)).
  OccluderUpdateSummary IntegrateLattice(const std::vector<float>& p_dynamic,
                                         const std::vector<cv::Mat>& foreground_share, int frame,
                                         OccluderMap* map);

  /// Max-pools p_object onto the occluder lattice (values below p_dynamic_min dropped).
  void PoolDynamicGrid(const openvdb::FloatGrid& p_object, std::vector<float>* p_dynamic) const;

  const VolumeSpec& lattice() const { return lattice_; }
  const Eigen::Vector3i& dims() const { return dims_; }
  const Eigen::Vector3i& index_min() const { return index_min_; }
  long NumVoxels() const { return static_cast<long>(dims_.prod()); }
  long Index(const Eigen::Vector3i& ijk) const {
    const Eigen::Vector3i d = ijk - index_min_;
    return (static_cast<long>(d.z()) * dims_.y() + d.y()) * dims_.x() + d.x();
  }
  Eigen::Vector3i IjkOf(long index) const;
  /// Cameras that see the voxel centre (in front, inside the image).
  int ViewsSeen(long index) const { return views_seen_[index]; }
  const std::vector<Camera>& cameras() const { return cameras_; }
  size_t ScratchBytes() const;

 private:
  struct Scratch;
  std::vector<Camera> cameras_;
  VolumeSpec lattice_;
  Eigen::Vector3i index_min_, dims_;
  OccluderIntegratorOptions options_;
  std::vector<uint8_t> views_seen_;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace obscura
