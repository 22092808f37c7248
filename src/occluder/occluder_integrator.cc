// SPDX-License-Identifier: Apache-2.0
/// @file occluder_integrator.cc
/// @brief Per-frame occluder update: pooling, per-view depth buffers, eq. (10)-(12) evidence,
///        batched tree accumulation. The only OpenVDB-heavy translation unit besides the export.
#include "obscura/occluder/occluder_integrator.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "obscura/core/error.h"
#include "obscura/core/options_error.h"
#include "obscura/occluder/occluder_model.h"
#include "obscura/occluder/view_depth_buffer.h"

namespace obscura {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Projects lattice voxels of one row (fixed j, k; i = 0 ... nx-1) into one camera.
struct RowProjector {
  const Camera* camera = nullptr;
  Eigen::Vector3d base, step;  // camera-frame point of i = 0 and its increment per voxel
  bool distorted = false;

  void Start(const Camera& cam, const Eigen::Vector3d& row_start_in_world, double res) {
    camera = &cam;
    base = cam.PointInCamera(row_start_in_world);
    step = cam.cam_from_world_R.col(0) * res;
    distorted = cam.HasDistortion();
  }
  /// Pixel index and depth of voxel di along the row; false if not seen.
  bool Pixel(int di, int* pixel, float* depth) const {
    const Eigen::Vector3d p = base + static_cast<double>(di) * step;
    if (!(p.z() > Camera::kMinDepthM)) return false;
    double u, v;
    if (!distorted) {
      const Eigen::Matrix3d& K = camera->K;
      const double inv_z = 1.0 / p.z();
      u = K(0, 0) * p.x() * inv_z + K(0, 1) * p.y() * inv_z + K(0, 2);
      v = K(1, 1) * p.y() * inv_z + K(1, 2);
    } else {
      Eigen::Vector2d uv;
      if (!camera->ProjectFromCamera(p, &uv)) return false;
      u = uv.x();
      v = uv.y();
    }
    const double fu = std::floor(u + 0.5), fv = std::floor(v + 0.5);
    if (fu < 0 || fv < 0 || fu >= camera->image_width || fv >= camera->image_height) return false;
    *pixel = static_cast<int>(fv) * camera->image_width + static_cast<int>(fu);
    *depth = static_cast<float>(p.z());
    return true;
  }
};

/// How a block of voxel centres projects into one view.
enum class BlockSight { kNone, kSome, kAll };

template <typename Body>
void ForRange(long n, bool threaded, const Body& body) {
  if (!threaded) {
    body(0L, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<long>(0, n, 1),
                    [&](const tbb::blocked_range<long>& r) { body(r.begin(), r.end()); });
}

}  // namespace

struct OccluderIntegrator::Scratch {
  std::vector<long> sparse_index;         // P_G: ascending lattice indices with p >= p_dynamic_min
  std::vector<float> sparse_p;            //      and their p
  ProbabilityCells cells;                 // pooled cells with p >= p_dynamic_min
  std::vector<ViewDepthBuffer> buffers;   // one per view
  std::vector<float> cell_terms;          // cells x views: robust view term (NaN: not seen)
  std::vector<ProbabilityCells> view_cells;  // per view: corroborated cells
  /// Evidence of one chunk of lattice rows. Two of them: the tree takes chunk c while the
  /// evidence of chunk c + 1 is computed.
  struct Chunk {
    std::vector<int64_t> evidence_q;      // per voxel of the chunk
    std::vector<uint8_t> has_evidence;    // per voxel of the chunk (valid in row_any rows)
    std::vector<uint8_t> views_seen;      // per voxel of the chunk: cameras that see it
    std::vector<uint8_t> reliability_q;   // per voxel of the chunk x view
    std::vector<uint8_t> see_through_q;   // per voxel of the chunk x view
    std::vector<uint8_t> row_any;         // per lattice row of the chunk: has evidence
    size_t Bytes() const {
      return evidence_q.capacity() * sizeof(int64_t) + has_evidence.capacity() +
             views_seen.capacity() + reliability_q.capacity() + see_through_q.capacity() + row_any.capacity();
    }
  };
  Chunk chunks[2];
  std::vector<uint32_t> block_views;      // per culling block: views whose box touches coverage
  std::vector<uint8_t> block_dynamic;     // per culling block: holds a dynamic cell
};

bool OccluderIntegratorOptions::Check(std::string* error) const {
  std::ostringstream msg;
  if (!(p_dynamic_min > 0 && p_dynamic_min < 1)) msg << "p_dynamic_min must be in (0, 1); ";
  if (min_views < 1) msg << "min_views must be >= 1; ";
  if (!(p_view_miss > 0 && p_view_miss < 1)) msg << "p_view_miss must be in (0, 1); ";
  if (chunk_voxels < 1) msg << "chunk_voxels must be >= 1; ";
  if (error) *error = msg.str();
  return msg.str().empty();
}

OccluderIntegrator::OccluderIntegrator(std::vector<Camera> cameras, const VolumeSpec& volume,
                                       double resolution_m, const OccluderIntegratorOptions& options)
    : cameras_(std::move(cameras)), options_(options), scratch_(std::make_unique<Scratch>()) {
  CheckOptions(options, "occluder integrator options");
  if (!(resolution_m > 0)) throw InputError("occluder resolution must be > 0");
  if (cameras_.empty() || static_cast<int>(cameras_.size()) > OccluderMap::kMaxViews)
    throw InputError("occluder inference needs 1 ... " + std::to_string(OccluderMap::kMaxViews) +
                     " cameras, got " + std::to_string(cameras_.size()));
  lattice_ = volume;
  lattice_.voxel_size_m = resolution_m;
  index_min_ = lattice_.IndexMin();
  dims_ = lattice_.Dims();
  const Eigen::Vector3i index_max = lattice_.IndexMax();
  if ((dims_.array() <= 0).any())
    throw InputError("occluder lattice of the volume is empty at " + std::to_string(resolution_m) + " m");
  if ((index_min_.array() < -32768).any() || (index_max.array() > 32767).any())
    throw InputError("volume exceeds the OctoMap key range at occluder resolution " +
                     std::to_string(resolution_m) + " m (+-32768 voxels per axis)");
  BuildBlocks();
}

namespace {
/// Conservative pixel box of the voxel centres in the world box [lo, hi] (a block) in one camera,
/// and whether all, some or none of them are seen (PixelOfPoint's test: in front of the camera,
/// rounded pixel inside the image). For a pinhole camera u and v are linear-fractional in the
/// point, so over a box with every corner in front of the camera their extremes are at the
/// corners; the box is widened by one pixel for rounding. A box that straddles the camera plane,
/// or a camera with lens distortion, gets the whole image ("some").
BlockSight BlockPixelBox(const Camera& cam, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                         int* u0, int* u1, int* v0, int* v1) {
  const double kMargin = 1e-6;  // metres of depth, far above the rounding of the projection
  double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  double u_min = z_min, u_max = -z_min, v_min = z_min, v_max = -z_min;
  const Eigen::Matrix3d& K = cam.K;
  bool all_in_front = true;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                                 (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d p = cam.PointInCamera(corner);
    z_min = std::min(z_min, p.z());
    z_max = std::max(z_max, p.z());
    if (!(p.z() > Camera::kMinDepthM + kMargin)) {
      all_in_front = false;
      continue;
    }
    const double u = (K(0, 0) * p.x() + K(0, 1) * p.y()) / p.z() + K(0, 2);
    const double v = K(1, 1) * p.y() / p.z() + K(1, 2);
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  const int w = cam.image_width, h = cam.image_height;
  if (z_max < Camera::kMinDepthM - kMargin) return BlockSight::kNone;
  if (!all_in_front || cam.HasDistortion()) {
    *u0 = 0, *u1 = w - 1, *v0 = 0, *v1 = h - 1;
    return BlockSight::kSome;
  }
  // Pixel of a centre: floor(u + 0.5) in [0, w - 1]; one pixel of slack on each side.
  *u0 = std::max(0, static_cast<int>(std::floor(u_min + 0.5)) - 1);
  *u1 = std::min(w - 1, static_cast<int>(std::floor(u_max + 0.5)) + 1);
  *v0 = std::max(0, static_cast<int>(std::floor(v_min + 0.5)) - 1);
  *v1 = std::min(h - 1, static_cast<int>(std::floor(v_max + 0.5)) + 1);
  if (*u1 < *u0 || *v1 < *v0) return BlockSight::kNone;
  const bool all_inside = u_min >= 0.0 && u_max <= w - 1.0 && v_min >= 0.0 && v_max <= h - 1.0;
  return all_inside ? BlockSight::kAll : BlockSight::kSome;
}
}  // namespace

long OccluderIntegrator::BlockOf(long index) const {
  const int B = kCullBlockVoxels;
  const long i = index % dims_.x();
  const long rest = index / dims_.x();
  const long j = rest % dims_.y(), k = rest / dims_.y();
  return ((k / B) * blocks_.y() + j / B) * blocks_.x() + i / B;
}

void OccluderIntegrator::BuildBlocks() {
  const int B = kCullBlockVoxels;
  const int n = static_cast<int>(cameras_.size());
  const double res = lattice_.voxel_size_m;
  blocks_ = (dims_.array() + (B - 1)) / B;
  const long num_blocks = static_cast<long>(blocks_.prod());
  block_boxes_.assign(static_cast<size_t>(num_blocks) * n, PixelBox{});
  std::vector<long> inferable(static_cast<size_t>(num_blocks), 0);
  ForRange(num_blocks, options_.threaded, [&](long b0, long b1) {
    std::vector<int> some;
    RowProjector proj;
    for (long b = b0; b < b1; ++b) {
      const Eigen::Vector3i bijk(static_cast<int>(b % blocks_.x()),
                                 static_cast<int>((b / blocks_.x()) % blocks_.y()),
                                 static_cast<int>(b / (static_cast<long>(blocks_.x()) * blocks_.y())));
      const Eigen::Vector3i lo = bijk * B;                                     // lattice offsets
      const Eigen::Vector3i hi = (lo.array() + B).min(dims_.array()) - 1;  // inclusive
      const Eigen::Vector3d lo_m = (index_min_ + lo).cast<double>() * res;
      const Eigen::Vector3d hi_m = (index_min_ + hi).cast<double>() * res;
      int all = 0;
      some.clear();
      for (int v = 0; v < n; ++v) {
        int u0, u1, v0, v1;
        const BlockSight sight = BlockPixelBox(cameras_[v], lo_m, hi_m, &u0, &u1, &v0, &v1);
        if (sight == BlockSight::kNone) continue;
        PixelBox& box = block_boxes_[static_cast<size_t>(b) * n + v];
        box.u0 = static_cast<int16_t>(u0), box.u1 = static_cast<int16_t>(u1);
        box.v0 = static_cast<int16_t>(v0), box.v1 = static_cast<int16_t>(v1);
        if (sight == BlockSight::kAll) ++all; else some.push_back(v);
      }
      // Voxels seen by >= min_views cameras (the summary's inferable count).
      const long block_voxels = ((hi - lo).array() + 1).cast<long>().prod();
      if (all >= options_.min_views) {
        inferable[b] = block_voxels;
      } else if (all + static_cast<int>(some.size()) >= options_.min_views) {
        for (int k = lo.z(); k <= hi.z(); ++k)
          for (int j = lo.y(); j <= hi.y(); ++j) {
            const Eigen::Vector3d start =
                Eigen::Vector3i(index_min_.x(), index_min_.y() + j, index_min_.z() + k).cast<double>() * res;
            for (int di = lo.x(); di <= hi.x(); ++di) {
              int count = all;
              for (int v : some) {
                proj.Start(cameras_[v], start, res);
                int pix;
                float depth;
                if (proj.Pixel(di, &pix, &depth)) ++count;
              }
              if (count >= options_.min_views) ++inferable[b];
            }
          }
      }
    }
  });
  inferable_voxels_ = 0;
  for (long c : inferable) inferable_voxels_ += c;
}

int OccluderIntegrator::ViewsSeen(long index) const {
  const Eigen::Vector3i ijk = IjkOf(index);
  const double res = lattice_.voxel_size_m;
  const Eigen::Vector3d start = Eigen::Vector3i(index_min_.x(), ijk.y(), ijk.z()).cast<double>() * res;
  RowProjector proj;
  int count = 0;
  for (const Camera& cam : cameras_) {
    proj.Start(cam, start, res);
    int pix;
    float depth;
    if (proj.Pixel(ijk.x() - index_min_.x(), &pix, &depth)) ++count;
  }
  return count;
}

OccluderIntegrator::~OccluderIntegrator() = default;

Eigen::Vector3i OccluderIntegrator::IjkOf(long index) const {
  const int i = static_cast<int>(index % dims_.x());
  const long rest = index / dims_.x();
  return index_min_ + Eigen::Vector3i(i, static_cast<int>(rest % dims_.y()),
                                      static_cast<int>(rest / dims_.y()));
}

size_t OccluderIntegrator::ScratchBytes() const {
  size_t bytes = block_boxes_.capacity() * sizeof(PixelBox) +
                 scratch_->block_views.capacity() * sizeof(uint32_t) +
                 scratch_->block_dynamic.capacity() + scratch_->chunks[0].Bytes() +
                 scratch_->chunks[1].Bytes() +
                 scratch_->cell_terms.capacity() * sizeof(float) +
                 scratch_->sparse_index.capacity() * sizeof(long) +
                 scratch_->sparse_p.capacity() * sizeof(float) +
                 scratch_->cells.p.capacity() * (sizeof(float) + sizeof(Eigen::Vector3f));
  for (const auto& b : scratch_->buffers) bytes += b.memory_bytes();
  for (const auto& c : scratch_->view_cells)
    bytes += c.p.capacity() * (sizeof(float) + sizeof(Eigen::Vector3f));
  return bytes;
}

void OccluderIntegrator::PoolDynamicGrid(const openvdb::FloatGrid& p_object,
                                         std::vector<float>* p_dynamic) const {
  std::vector<long> index;
  std::vector<float> p;
  PoolDynamicGridSparse(p_object, &index, &p);
  p_dynamic->assign(static_cast<size_t>(NumVoxels()), 0.0f);
  for (size_t a = 0; a < index.size(); ++a) (*p_dynamic)[static_cast<size_t>(index[a])] = p[a];
}

void OccluderIntegrator::PoolDynamicGridSparse(const openvdb::FloatGrid& p_object,
                                               std::vector<long>* index, std::vector<float>* p_out) const {
  const double res = lattice_.voxel_size_m;
  const float p_min = static_cast<float>(options_.p_dynamic_min);
  const Eigen::Vector3i index_max = lattice_.IndexMax();
  // Max-pool into a sparse grid indexed by the occluder lattice (cached accessor writes), then
  // list its cells in lattice order: memory and time grow with the dynamic content only.
  openvdb::FloatGrid::Ptr pooled = openvdb::FloatGrid::create(0.0f);
  auto acc = pooled->getAccessor();
  auto deposit = [&](const openvdb::Coord& c, float p) {
    const openvdb::Vec3d w = p_object.indexToWorld(c);
    const Eigen::Vector3i ijk(static_cast<int>(std::lround(w.x() / res)),
                              static_cast<int>(std::lround(w.y() / res)),
                              static_cast<int>(std::lround(w.z() / res)));
    if ((ijk.array() < index_min_.array()).any() || (ijk.array() > index_max.array()).any()) return;
    const openvdb::Coord key(ijk.x(), ijk.y(), ijk.z());
    float old = 0.0f;
    if (!acc.probeValue(key, old) || p > old) acc.setValue(key, p);
  };
  for (auto it = p_object.cbeginValueOn(); it; ++it) {
    const float p = *it;
    if (!(p >= p_min)) continue;
    if (it.isVoxelValue()) {
      deposit(it.getCoord(), p);
    } else {
      openvdb::CoordBBox bbox;
      it.getBoundingBox(bbox);
      for (auto c = bbox.begin(); c; ++c) deposit(*c, p);
    }
  }
  std::vector<std::pair<long, float>> pairs;
  pairs.reserve(pooled->activeVoxelCount());
  for (auto it = pooled->cbeginValueOn(); it; ++it)
    pairs.emplace_back(Index(Eigen::Vector3i(it.getCoord().x(), it.getCoord().y(), it.getCoord().z())), *it);
  std::sort(pairs.begin(), pairs.end());  // indices are unique here
  index->resize(pairs.size());
  p_out->resize(pairs.size());
  for (size_t a = 0; a < pairs.size(); ++a) {
    (*index)[a] = pairs[a].first;
    (*p_out)[a] = pairs[a].second;
  }
}

void OccluderIntegrator::SetCorroborationViewMiss(std::vector<cv::Mat> p_view_miss_pixels) {
  if (!p_view_miss_pixels.empty()) {
    if (p_view_miss_pixels.size() != cameras_.size())
      throw std::invalid_argument("SetCorroborationViewMiss: one map per camera");
    for (size_t i = 0; i < cameras_.size(); ++i) {
      const cv::Mat& m = p_view_miss_pixels[i];
      if (m.type() != CV_32FC1 || m.cols != cameras_[i].image_width || m.rows != cameras_[i].image_height ||
          !m.isContinuous())
        throw std::invalid_argument("SetCorroborationViewMiss: camera " + cameras_[i].name +
                                    ": need a continuous CV_32FC1 map of the image size");
    }
  }
  corroboration_view_miss_ = std::move(p_view_miss_pixels);
}

void OccluderIntegrator::SetCorroborationOcclusion(std::vector<ViewOcclusion> occlusion) {
  bool any = false;
  for (const ViewOcclusion& o : occlusion) any = any || !o.Empty();
  if (!any) occlusion.clear();
  if (!occlusion.empty() && occlusion.size() != cameras_.size())
    throw std::invalid_argument("SetCorroborationOcclusion: one entry per camera");
  for (size_t i = 0; i < occlusion.size(); ++i)
    if (!occlusion[i].Empty() &&
        (occlusion[i].front_depth_m.type() != CV_32FC1 || occlusion[i].p_front.type() != CV_32FC1 ||
         occlusion[i].front_depth_m.cols != cameras_[i].image_width ||
         occlusion[i].front_depth_m.rows != cameras_[i].image_height || !occlusion[i].front_depth_m.isContinuous() ||
         occlusion[i].p_front.size() != occlusion[i].front_depth_m.size() || !occlusion[i].p_front.isContinuous()))
      throw std::invalid_argument("SetCorroborationOcclusion: camera " + cameras_[i].name +
                                  ": need continuous CV_32FC1 maps of the image size");
  corroboration_occlusion_ = std::move(occlusion);
}

OccluderUpdateSummary OccluderIntegrator::Integrate(const openvdb::FloatGrid& p_object,
                                                    const std::vector<cv::Mat>& foreground_share,
                                                    int frame, OccluderMap* map) {
  const auto t0 = Clock::now();
  PoolDynamicGridSparse(p_object, &scratch_->sparse_index, &scratch_->sparse_p);
  const double pool_s = Since(t0);
  OccluderUpdateSummary summary = IntegrateSparse(foreground_share, frame, map);
  summary.seconds_pool = pool_s;
  summary.seconds_total += pool_s;
  return summary;
}

OccluderUpdateSummary OccluderIntegrator::IntegrateLattice(const std::vector<float>& p_dynamic,
                                                           const std::vector<cv::Mat>& shares,
                                                           int frame, OccluderMap* map) {
  if (static_cast<long>(p_dynamic.size()) != NumVoxels())
    throw std::invalid_argument("IntegrateLattice: p_dynamic does not match the lattice");
  const float p_min = static_cast<float>(options_.p_dynamic_min);
  scratch_->sparse_index.clear();
  scratch_->sparse_p.clear();
  for (long idx = 0; idx < NumVoxels(); ++idx)
    if (p_dynamic[idx] >= p_min) {
      scratch_->sparse_index.push_back(idx);
      scratch_->sparse_p.push_back(p_dynamic[idx]);
    }
  return IntegrateSparse(shares, frame, map);
}

OccluderUpdateSummary OccluderIntegrator::IntegrateSparse(const std::vector<cv::Mat>& shares,
                                                          int frame, OccluderMap* map) {
  const auto t0 = Clock::now();
  const int n = static_cast<int>(cameras_.size());
  const double res = lattice_.voxel_size_m;
  // --- validation: nothing is modified before this passes --------------------------------
  if (!map) throw std::invalid_argument("IntegrateLattice: null map");
  if (map->num_views() != n)
    throw InputError("occluder map has " + std::to_string(map->num_views()) + " cameras, the scene " +
                     std::to_string(n));
  if (std::abs(map->resolution_m() - res) > 1e-12 * res)
    throw InputError("occluder map resolution " + std::to_string(map->resolution_m()) +
                     " m differs from the integrator's " + std::to_string(res) + " m");
  if (map->HasFrame(frame))
    throw InputError("frame " + std::to_string(frame) + " is already accumulated in the occluder map");
  if (static_cast<int>(shares.size()) != n)
    throw InputError("frame " + std::to_string(frame) + ": " + std::to_string(shares.size()) +
                     " foreground maps for " + std::to_string(n) + " cameras");
  for (int i = 0; i < n; ++i) {
    const cv::Mat& m = shares[i];
    if (m.type() != CV_32FC1 || m.cols != cameras_[i].image_width ||
        m.rows != cameras_[i].image_height || !m.isContinuous())
      throw InputError("frame " + std::to_string(frame) + ", camera " + cameras_[i].name +
                       ": foreground map must be continuous CV_32FC1 of " +
                       std::to_string(cameras_[i].image_width) + "x" +
                       std::to_string(cameras_[i].image_height));
  }
  OccluderUpdateSummary summary;
  summary.frame = frame;
  summary.lattice_voxels = NumVoxels();
  Scratch& s = *scratch_;

  // --- 1. dynamic cells --------------------------------------------------------------------
  const float p_min = static_cast<float>(options_.p_dynamic_min);
  s.cells.Clear();
  s.cells.cell_size_m = res;
  for (size_t a = 0; a < s.sparse_index.size(); ++a) {
    s.cells.centers_in_world.push_back((IjkOf(s.sparse_index[a]).cast<double>() * res).cast<float>());
    s.cells.p.push_back(s.sparse_p[a]);
  }
  summary.dynamic_cells = static_cast<long>(s.cells.size());

  const OccluderModelOptions& model = map->options().model;
  // --- 2. per-view depth buffers ------------------------------------------------------------
  auto t1 = Clock::now();
  s.buffers.resize(n);
  if (options_.corroborate) {
    // Robust consistent view terms at every cell centre (silhouette_sensor.h, kRobust):
    // log(ε + (1 - ε) exp(E_j - c)), E_j = log 𝒫_1 - log 𝒫_∅ of the share m (eq. 24's sensor).
    const long num_cells = static_cast<long>(s.cells.size());
    const double pd = model.p_detect, eps = options_.p_view_miss;
    const double c = std::log(pd / (1.0 - pd));
    const bool eps_maps = !corroboration_view_miss_.empty();
    const bool known = !corroboration_occlusion_.empty();
    s.cell_terms.resize(static_cast<size_t>(num_cells) * n);
    ForRange(num_cells, options_.threaded, [&](long c0, long c1) {
      for (long cell = c0; cell < c1; ++cell) {
        const Eigen::Vector3d x = s.cells.centers_in_world[cell].cast<double>();
        for (int v = 0; v < n; ++v) {
          int pix;
          float depth;
          float& term = s.cell_terms[static_cast<size_t>(cell) * n + v];
          if (!PixelOfPoint(cameras_[v], x, &pix, &depth)) {
            term = std::numeric_limits<float>::quiet_NaN();
            continue;
          }
          const double m = std::clamp(static_cast<double>(shares[v].ptr<float>()[pix]), 0.0, 1.0);
          const double e = std::log((pd * m + (1 - pd) * (1 - m)) / ((1 - pd) * m + pd * (1 - m)));
          // The view's miss probability where the cell projects: the hull's estimate for this view
          // and image region when given (SetCorroborationViewMiss), else the constant.
          const double ev = eps_maps ? static_cast<double>(corroboration_view_miss_[v].ptr<float>()[pix]) : eps;
          // Hidden by a known (reliable) occluder with probability h: the view says nothing about
          // the cell then (the occluder-aware view term, Sect. 3.1.6), so it cannot contradict it.
          double h = 0.0;
          if (known && !corroboration_occlusion_[v].Empty() &&
              depth > corroboration_occlusion_[v].front_depth_m.ptr<float>()[pix])
            h = std::clamp(static_cast<double>(corroboration_occlusion_[v].p_front.ptr<float>()[pix]), 0.0, 1.0);
          term = static_cast<float>(std::log(h + (1.0 - h) * (ev + (1.0 - ev) * std::exp(e - c))));
        }
      }
    });
    s.view_cells.resize(n);
    ForRange(n, options_.threaded, [&](long v0, long v1) {
      for (long v = v0; v < v1; ++v) {
        ProbabilityCells& vc = s.view_cells[v];
        vc.Clear();
        vc.cell_size_m = res;
        for (long cell = 0; cell < num_cells; ++cell) {
          const float* t = s.cell_terms.data() + static_cast<size_t>(cell) * n;
          double logit = c;  // uninformative prior 0.5, plus c once (kRobust)
          for (int j = 0; j < n; ++j)
            if (j != v && !std::isnan(t[j])) logit += t[j];
          const float p = std::min(s.cells.p[cell], static_cast<float>(Sigmoid(logit)));
          if (p < p_min) continue;
          vc.centers_in_world.push_back(s.cells.centers_in_world[cell]);
          vc.p.push_back(p);
        }
        s.buffers[v].Build(cameras_[v], vc);
      }
    });
  } else {
    ForRange(n, options_.threaded, [&](long v0, long v1) {
      for (long v = v0; v < v1; ++v) s.buffers[v].Build(cameras_[v], s.cells);
    });
  }
  for (const auto& b : s.buffers) summary.splat_entries += static_cast<long>(b.splat_entries());
  summary.seconds_buffers = Since(t1);

  // --- 3. evidence of eqs. (10)-(12) -----------------------------------------------------
  t1 = Clock::now();
  const float exclusion = static_cast<float>(0.5 * res);
  const long rows = static_cast<long>(dims_.y()) * dims_.z();
  const long nx = dims_.x();
  const bool any_dynamic = !s.cells.p.empty();
  const long rows_per_chunk = std::max(1L, options_.chunk_voxels / nx);
  const bool cull = options_.cull_frusta;
  const int B = kCullBlockVoxels;
  const uint32_t all_views = n >= 32 ? ~0u : ((1u << n) - 1u);
  // Frustum culling: per block, the views whose pixel box touches a covered tile of their buffer,
  // and whether the block holds a dynamic cell (P_G > 0 at X). A voxel outside every such block
  // has no dynamic cell on any viewing line and none at X: no evidence, exactly as if visited.
  if (cull && any_dynamic) {
    const long num_blocks = static_cast<long>(blocks_.prod());
    s.block_views.resize(static_cast<size_t>(num_blocks));
    ForRange(num_blocks, options_.threaded, [&](long b0, long b1) {
      for (long b = b0; b < b1; ++b) {
        uint32_t mask = 0;
        const PixelBox* box = block_boxes_.data() + static_cast<size_t>(b) * n;
        for (int v = 0; v < n; ++v)
          if (!box[v].Empty() && s.buffers[v].AnyCoveredIn(box[v].u0, box[v].u1, box[v].v0, box[v].v1))
            mask |= 1u << v;
        s.block_views[b] = mask;
      }
    });
    s.block_dynamic.assign(static_cast<size_t>(num_blocks), 0);
    for (long idx : s.sparse_index) s.block_dynamic[BlockOf(idx)] = 1;
  }
  summary.inferable_voxels = inferable_voxels_;
  std::atomic<long> visited{0};
  map->BeginFrame(frame);
  double tree_s = 0, evidence_s = 0;
  long voxels_updated = 0;
  // Accumulation of one chunk (one chunk at a time, in chunk order; batched or voxel by voxel).
  auto add_chunk_to_tree = [&, map](const Scratch::Chunk* ch, long first_idx, long chunk_rows) {
    const auto t_tree = Clock::now();
    if (options_.batched_tree_insert) {
      OccluderEvidenceChunk chunk;
      chunk.index_min = index_min_;
      chunk.dims = dims_;
      chunk.first_row = first_idx / nx;
      chunk.num_rows = chunk_rows;
      chunk.evidence_q = ch->evidence_q.data();
      chunk.has_evidence = ch->has_evidence.data();
      chunk.views_seen = ch->views_seen.data();
      chunk.reliability_q = ch->reliability_q.data();
      chunk.row_any = ch->row_any.data();
      chunk.see_through_q = ch->see_through_q.data();
      voxels_updated += map->AddEvidenceChunk(chunk, options_.threaded);
      tree_s += Since(t_tree);
      return;
    }
    for (long local_row = 0; local_row < chunk_rows; ++local_row) {
      if (!ch->row_any[local_row]) continue;
      for (long local = local_row * nx; local < (local_row + 1) * nx; ++local) {
        if (!ch->has_evidence[local]) continue;
        map->AddEvidence(IjkOf(first_idx + local), ch->evidence_q[local], ch->views_seen[local],
                         ch->reliability_q.data() + static_cast<size_t>(local) * n,
                         ch->see_through_q.data() + static_cast<size_t>(local) * n);
        ++voxels_updated;
      }
    }
    tree_s += Since(t_tree);
  };
  tbb::task_group tree_task;  // the tree update of the previous chunk, overlapping this one's evidence
  bool tree_pending = false;
  // Chunks of whole lattice rows: evidence in parallel into the chunk's buffers, then added to the
  // tree (AddEvidenceChunk; identical maps for any chunk size).
  long chunk_number = 0;
  std::vector<long> group_rows;     // the chunk's rows, grouped by culling block row (below)
  std::vector<size_t> group_begin;  // each group's first entry in group_rows, then the end
  for (long chunk_r0 = 0; chunk_r0 < rows && any_dynamic; chunk_r0 += rows_per_chunk, ++chunk_number) {
    const auto t_chunk = Clock::now();
    const long chunk_r1 = std::min(rows, chunk_r0 + rows_per_chunk);
    const long first_idx = chunk_r0 * nx;
    const long chunk_n = (chunk_r1 - chunk_r0) * nx;
    Scratch::Chunk& ch = s.chunks[chunk_number % 2];
    ch.evidence_q.resize(chunk_n);
    ch.has_evidence.resize(chunk_n);
    ch.views_seen.resize(chunk_n);
    ch.reliability_q.resize(static_cast<size_t>(chunk_n) * n);
    ch.see_through_q.resize(static_cast<size_t>(chunk_n) * n);
    ch.row_any.assign(static_cast<size_t>(chunk_r1 - chunk_r0), 0);
    // Tiles: the chunk's rows grouped by culling block row (k / B, j / B), at most B x B rows.
    // A group is traversed block by block along x, and within a block row by row, so the voxels
    // visited in a row of time are one culling block (its part in this chunk): their pixels lie in
    // a small window of each view's share map and depth buffer, which stays in cache, instead of
    // a whole lattice row's line across every image (a cache miss per voxel and view). Each
    // voxel's arithmetic is unchanged and written to its own slot: the map is identical.
    group_rows.clear();
    group_begin.clear();
    {
      const long ny = dims_.y(), k_first = chunk_r0 / ny, k_last = (chunk_r1 - 1) / ny;
      for (long kb = k_first / B; kb <= k_last / B; ++kb)
        for (long jb = 0; jb < blocks_.y(); ++jb) {
          const size_t begin = group_rows.size();
          for (long k = std::max(kb * B, k_first); k <= std::min(kb * B + B - 1, k_last); ++k)
            for (long j = jb * B; j < std::min(jb * B + B, ny); ++j) {
              const long r = k * ny + j;
              if (r >= chunk_r0 && r < chunk_r1) group_rows.push_back(r);
            }
          if (group_rows.size() > begin) group_begin.push_back(begin);
        }
      group_begin.push_back(group_rows.size());
    }
    ForRange(static_cast<long>(group_begin.size()) - 1, options_.threaded, [&](long g0, long g1) {
      std::vector<RowProjector> proj(n);
      std::vector<size_t> next(static_cast<size_t>(B) * B);  // per row of the group: sparse-list cursor
      std::vector<uint8_t> any_evidence(static_cast<size_t>(B) * B);
      std::vector<ViewObservation> obs(n);
      std::vector<int> obs_view(n);
      std::vector<const float*> share_of_view(n);  // m per pixel (validated continuous CV_32FC1)
      for (int v = 0; v < n; ++v) share_of_view[v] = shares[v].ptr<float>();
      long task_visited = 0;
      for (long g = g0; g < g1; ++g) {
        const long* rows_of_group = group_rows.data() + group_begin[g];
        const long group_size = static_cast<long>(group_begin[g + 1] - group_begin[g]);
        const long r_first = rows_of_group[0];
        // Culling blocks of these rows: block (ib, j_off / B, k_off / B) holds voxels ib*B ... .
        const long block_row =
            ((r_first / dims_.y() / B) * blocks_.y() + (r_first % dims_.y()) / B) * blocks_.x();
        if (cull) {
          bool any_block = false;
          for (long ib = 0; ib < blocks_.x() && !any_block; ++ib)
            any_block = s.block_views[block_row + ib] != 0 || s.block_dynamic[block_row + ib] != 0;
          if (!any_block) continue;
        }
        for (long q = 0; q < group_size; ++q) {
          const long r = rows_of_group[q];
          uint8_t* row_flags = ch.has_evidence.data() + (r - chunk_r0) * nx;
          std::fill(row_flags, row_flags + nx, uint8_t{0});
          // P_G at X from the sorted sparse list (indices ascend along the row).
          next[q] = static_cast<size_t>(
              std::lower_bound(s.sparse_index.begin(), s.sparse_index.end(), r * nx) - s.sparse_index.begin());
          any_evidence[q] = 0;
        }
        for (long ib = 0; ib < blocks_.x(); ++ib) {
          const uint32_t views = cull ? s.block_views[block_row + ib] : all_views;
          if (cull && views == 0 && s.block_dynamic[block_row + ib] == 0) continue;
          const int di_end = static_cast<int>(std::min<long>(nx, (ib + 1) * B));
          for (long q = 0; q < group_size; ++q) {
            const long r = rows_of_group[q];
            const long j_off = r % dims_.y(), k_off = r / dims_.y();
            const Eigen::Vector3d start =
                Eigen::Vector3i(index_min_.x(), index_min_.y() + static_cast<int>(j_off),
                                index_min_.z() + static_cast<int>(k_off)).cast<double>() * res;
            for (int v = 0; v < n; ++v) proj[v].Start(cameras_[v], start, res);
            size_t& cursor = next[q];
            for (int di = static_cast<int>(ib * B); di < di_end; ++di) {
              const long idx = r * nx + di;
              while (cursor < s.sparse_index.size() && s.sparse_index[cursor] < idx) ++cursor;
              const float p_here =
                  cursor < s.sparse_index.size() && s.sparse_index[cursor] == idx ? s.sparse_p[cursor] : 0.0f;
              if (cull && !(p_here > 0.0f)) {
                // Cheap exact pre-test: a covered pixel in one of the block's candidate views.
                bool covered = false;
                for (uint32_t m = views; m != 0 && !covered; m &= m - 1) {
                  const int v = __builtin_ctz(m);
                  int pix;
                  float depth;
                  covered = proj[v].Pixel(di, &pix, &depth) && !s.buffers[v].Empty(pix);
                }
                if (!covered) continue;
              }
              ++task_visited;
              bool dynamic_on_line = p_here > 0.0f;
              int count = 0;
              for (int v = 0; v < n; ++v) {
                int pix;
                float depth;
                if (!proj[v].Pixel(di, &pix, &depth)) continue;
                ViewObservation& o = obs[count];
                obs_view[count++] = v;
                const ViewDepthBuffer& buf = s.buffers[v];
                if (buf.Empty(pix)) {
                  o.p_front = o.p_back = 0.0;
                } else {
                  o.p_front = buf.MaxInFront(pix, depth - exclusion);  // P_Ĝ
                  o.p_back = buf.MaxBehind(pix, depth + exclusion);    // P_Ǧ
                  dynamic_on_line = dynamic_on_line || o.p_front > 0 || o.p_back > 0;
                }
                o.foreground_share = static_cast<double>(share_of_view[v][pix]);
              }
              // Not inferable (count = the cameras that see X), or eq. (10) says nothing about O.
              if (count < options_.min_views || !dynamic_on_line) continue;
              // Eq. (10): log F_t(1) - log F_t(0), views that do not see X omitted.
              const double e = FrameEvidence(model, p_here, obs.data(), count);
              const long local = idx - first_idx;
              ch.evidence_q[local] = OccluderMap::QuantizeLogOdds(e);
              ch.has_evidence[local] = 1;
              ch.views_seen[local] = static_cast<uint8_t>(count);
              any_evidence[q] = 1;
              uint8_t* rel = ch.reliability_q.data() + static_cast<size_t>(local) * n;
              std::fill(rel, rel + n, uint8_t{0});
              uint8_t* see = ch.see_through_q.data() + static_cast<size_t>(local) * n;
              std::fill(see, see + n, uint8_t{0});
              for (int c = 0; c < count; ++c) {  // eq. (12): per-view (1 - P_Ĝ) P_Ǧ, and its seen-through part
                rel[obs_view[c]] = static_cast<uint8_t>(255.0 * ReliabilityTerm(obs[c]) + 0.5);
                see[obs_view[c]] = static_cast<uint8_t>(255.0 * SeeThroughTerm(obs[c]) + 0.5);
              }
            }
          }
        }
        for (long q = 0; q < group_size; ++q)
          if (any_evidence[q]) ch.row_any[rows_of_group[q] - chunk_r0] = 1;
      }
      visited += task_visited;
    });
    evidence_s += Since(t_chunk);
    // The previous chunk's tree update (other buffer) must finish before this one starts.
    if (tree_pending) tree_task.wait();
    if (options_.threaded) {
      tree_task.run([&add_chunk_to_tree, c = &ch, first_idx, chunk_r0, chunk_r1] {
        add_chunk_to_tree(c, first_idx, chunk_r1 - chunk_r0);
      });
      tree_pending = true;
    } else {
      add_chunk_to_tree(&ch, first_idx, chunk_r1 - chunk_r0);
    }
  }
  if (tree_pending) tree_task.wait();
  summary.voxels_updated = voxels_updated;
  summary.voxels_visited = visited.load();
  // The tree updates overlap the evidence of the next chunk: the two may sum to more than the wall.
  summary.seconds_tree = tree_s;
  summary.seconds_evidence = evidence_s;
  summary.seconds_total = Since(t0);
  std::ostringstream msg;
  msg << "frame " << frame << ": " << summary.voxels_updated << " of " << summary.inferable_voxels
      << " inferable voxels updated (" << summary.voxels_visited << " visited) from "
      << summary.dynamic_cells << " dynamic cells";
  summary.message = msg.str();
  return summary;
}

}  // namespace obscura
