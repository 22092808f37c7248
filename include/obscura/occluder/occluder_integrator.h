// SPDX-License-Identifier: Apache-2.0
/// @file occluder_integrator.h
/// @brief One frame of static-occluder inference (Sect. 3.1, eqs. 1-12) into an OccluderMap.
///
/// Design: the occluder lattice is the reconstruction volume at the map's resolution. Per frame:
///  1. the dynamic posterior p(G) (a FloatGrid at any resolution, e.g. the probabilistic hull of
///     method part A) is max-pooled onto the occluder lattice (P_G of every occluder voxel);
///  2. per view, the pooled cells with p >= p_dynamic_min, corroborated by the other views
///     (`corroborate`), are splatted once into a ViewDepthBuffer (max-projection with depth;
///     never a ray march per voxel);
///  3. every voxel seen by >= min_views cameras is projected into each view (incrementally along
///     lattice rows) and reads P_Ĝ, P_Ǧ and the foreground share m at its pixel; a voxel gets
///     evidence only if something dynamic is on at least one of its viewing lines or at X
///     (otherwise eq. 10 carries no information about O and we add exactly nothing);
///     frustum culling (`cull_frusta`) visits only the voxels that can satisfy this: the lattice
///     is cut into blocks of kCullBlockVoxels^3 voxels, each block's conservative pixel box per
///     view is computed once per run, and per frame a block is visited only if it holds a dynamic
///     cell or its box touches a covered coverage tile of some view's buffer; in a visited block a
///     voxel is first projected into those views only, and only if one of its pixels is covered
///     (or P_G > 0 at X) into all views as before. The map is identical (tested);
///  4. evidence log F_t(1) - log F_t(0) (eq. 10) and the per-view reliability terms (eq. 12) are
///     computed in parallel, one chunk of lattice rows at a time, into reusable chunk buffers,
///     then added to the OctoMap tree (OccluderMap::AddEvidenceChunk: one descent per 16^3 tree
///     block, disjoint block rows in parallel; every voxel's update is a commutative integer sum
///     and max, so the map is the same for any chunk size, thread count or order).
/// "In front of X" / "behind X" exclude a band of half an occluder voxel around X's depth.
/// Scratch memory is sparse or blockwise: P_G is kept as the sorted list of dynamic cells, and the
/// per-voxel evidence is computed and added chunk by chunk (`chunk_voxels`), so memory grows with
/// the dynamic content, not with the volume; it is reused across frames, so it stays flat over
/// time. No dense per-lattice state: the count of cameras that see a voxel is computed when the
/// voxel is projected (the same test), the per-run state is per block (pixel boxes).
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
#include "obscura/volume/view_occlusion.h"

namespace obscura {

struct OccluderIntegratorOptions {
  /// Dynamic cells with p(G) below this are treated as empty (the hull stores p < 0.01 as 0).
  double p_dynamic_min = 0.01;
  /// Voxels seen by fewer cameras are not inferable and never receive evidence (the paper's
  /// minimum: two views for the dynamic shape plus one occluded view, Sect. 6).
  int min_views = 3;
  /// Corroborated viewing-line modes (docs/occluder.md, "Corroboration"): for view i, a dynamic
  /// cell on i's viewing line counts with min(P_G, q_-i), where q_-i is the probability that the
  /// cell is dynamic according to the *other* views alone, under the robust consistent sensor
  /// (silhouette_sensor.h, ViewFusion::kRobust): logit q_-i = c + Σ_{j != i} log(ε + (1 - ε)
  /// exp(E_j - c)), c = log(P_d / (1 - P_d)), E_j the view-j evidence at the cell centre from its
  /// foreground share. View i's own pixel is the observation eq. (11) explains, so it must not be
  /// in the prior of X̌ (the hull's P_G already contains it), and a cell that another view
  /// contradicts (hull majority-vote surplus, ghosts) cannot make view i's background pixel read as
  /// "vanished behind X". false: the hull's P_G for every view (the paper's literal form).
  bool corroborate = true;
  /// ε of the corroboration: probability that one of the other views misses a truly dynamic cell
  /// (segmentation miss, unmodelled occluder). One confidently contradicting view lowers q_-i from
  /// P_d to 0.65 at ε = 0.2, two to 0.28. In (0, 1).
  double p_view_miss = 0.2;
  /// Lattice voxels whose evidence is computed before it is added to the tree (whole lattice rows;
  /// at least one row). Bounds the scratch memory: (10 + V) bytes per voxel of a chunk instead of
  /// the whole lattice. The result does not depend on it (tested).
  long chunk_voxels = 1L << 20;
  /// Use TBB (false: serial; the result is identical either way).
  bool threaded = true;
  /// Add each chunk to the map with OccluderMap::AddEvidenceChunk (one descent per 16^3 tree
  /// block, block rows in parallel when `threaded`). false: AddEvidence voxel by voxel in lattice
  /// order (the reference path). The map is identical either way (tested).
  bool batched_tree_insert = true;
  /// Frustum culling (file comment, step 3): visit only the lattice blocks inside some view's
  /// dynamic frustum. false: every lattice voxel is projected into every view (the reference
  /// path; the map is identical either way, tested). The work then scales with the voxels near
  /// the dynamic cells' viewing lines, not with the volume.
  bool cull_frusta = true;
  bool Check(std::string* error) const;
};

struct OccluderUpdateSummary {
  int frame = -1;
  long lattice_voxels = 0;     ///< occluder voxels in the volume
  long inferable_voxels = 0;   ///< seen by >= min_views cameras
  long dynamic_cells = 0;      ///< pooled cells with p >= p_dynamic_min
  long splat_entries = 0;      ///< pixel entries rasterized over all views
  long voxels_updated = 0;     ///< voxels that received evidence
  long voxels_visited = 0;     ///< voxels projected (culling keeps this near voxels_updated)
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

  /// Corroboration with the hull's own per-view, per-region miss probabilities (adaptive fusion,
  /// view_miss_estimation.h): q_-i uses, for each other view j, ε_j at the cell's pixel instead of
  /// the constant `p_view_miss`. A person hidden from several views by the same occluder is then
  /// not contradicted by the other hidden views where their ε is high (their occluded image
  /// regions), so P_Ǧ and the reliability term reach P_d there (issue #20). One CV_32FC1 map of
  /// the image size per camera; empty: the constant. Kept for every later frame.
  void SetCorroborationViewMiss(std::vector<cv::Mat> p_view_miss_pixels);
  /// Corroboration with the known (reliable) occluders of the map before this frame (e.g.
  /// BuildViewOcclusion): a view that a known occluder hides from a cell with probability h says
  /// nothing about it (view term log(h + (1 - h)(ε + (1 - ε) e^{E - c})), Sect. 3.1.6), so the
  /// reliable map lets the occluder grow behind itself. Empty (or all entries empty): none.
  /// Kept until the next call.
  void SetCorroborationOcclusion(std::vector<ViewOcclusion> occlusion);

  /// Max-pools p_object onto the occluder lattice (values below p_dynamic_min dropped), dense.
  void PoolDynamicGrid(const openvdb::FloatGrid& p_object, std::vector<float>* p_dynamic) const;
  /// The same, sparse: ascending lattice indices of the cells with p >= p_dynamic_min and their p.
  void PoolDynamicGridSparse(const openvdb::FloatGrid& p_object, std::vector<long>* index,
                             std::vector<float>* p) const;

  const VolumeSpec& lattice() const { return lattice_; }
  const Eigen::Vector3i& dims() const { return dims_; }
  const Eigen::Vector3i& index_min() const { return index_min_; }
  long NumVoxels() const { return static_cast<long>(dims_.prod()); }
  long Index(const Eigen::Vector3i& ijk) const {
    const Eigen::Vector3i d = ijk - index_min_;
    return (static_cast<long>(d.z()) * dims_.y() + d.y()) * dims_.x() + d.x();
  }
  Eigen::Vector3i IjkOf(long index) const;
  /// Cameras that see the voxel centre (in front, inside the image); computed on demand.
  int ViewsSeen(long index) const;
  /// Voxels seen by >= min_views cameras (computed once per run).
  long InferableVoxels() const { return inferable_voxels_; }
  /// Edge of the culling blocks, lattice voxels.
  static constexpr int kCullBlockVoxels = 16;
  const std::vector<Camera>& cameras() const { return cameras_; }
  size_t ScratchBytes() const;

 private:
  struct Scratch;
  /// Integrate on the sparse P_G in scratch_ (sparse_index / sparse_p).
  OccluderUpdateSummary IntegrateSparse(const std::vector<cv::Mat>& foreground_share, int frame,
                                        OccluderMap* map);
  std::vector<Camera> cameras_;
  VolumeSpec lattice_;
  Eigen::Vector3i index_min_, dims_;
  OccluderIntegratorOptions options_;
  /// Conservative pixel box (inclusive, clipped) of a block's voxel centres in one view.
  struct PixelBox {
    int16_t u0 = 0, u1 = -1, v0 = 0, v1 = -1;
    bool Empty() const { return u1 < u0; }
  };
  long BlockOf(long index) const;
  void BuildBlocks();
  long inferable_voxels_ = 0;
  Eigen::Vector3i blocks_ = Eigen::Vector3i::Zero();  // block grid dims
  std::vector<PixelBox> block_boxes_;                 // block * cameras + view
  std::unique_ptr<Scratch> scratch_;
  std::vector<cv::Mat> corroboration_view_miss_;       // per view: ε per pixel (empty: options_.p_view_miss)
  std::vector<ViewOcclusion> corroboration_occlusion_;  // per view: known occluders (empty: none)
};

}  // namespace obscura
