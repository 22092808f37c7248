// SPDX-License-Identifier: Apache-2.0
/// @file occluder_integrator.cc
/// @brief Per-frame occluder update: pooling, per-view depth buffers, eq. (10)-(12) evidence,
///        serial tree accumulation. The only OpenVDB-heavy translation unit besides the export.
#include "obscura/occluder/occluder_integrator.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "obscura/core/error.h"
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
  std::vector<int64_t> evidence_q;        // per voxel of the current chunk
  std::vector<uint8_t> has_evidence;      // per voxel of the current chunk
  std::vector<uint8_t> reliability_q;     // per voxel of the current chunk x view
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
  std::string error;
  if (!options.Check(&error)) throw InputError("occluder integrator options: " + error);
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
  const long n = NumVoxels();
  views_seen_.assign(static_cast<size_t>(n), 0);
  const long rows = static_cast<long>(dims_.y()) * dims_.z();
  ForRange(rows, options_.threaded, [&](long r0, long r1) {
    RowProjector proj;
    for (long r = r0; r < r1; ++r) {
      const int j = index_min_.y() + static_cast<int>(r % dims_.y());
      const int k = index_min_.z() + static_cast<int>(r / dims_.y());
      const Eigen::Vector3d start = Eigen::Vector3i(index_min_.x(), j, k).cast<double>() * resolution_m;
      for (const Camera& cam : cameras_) {
        proj.Start(cam, start, resolution_m);
        for (int di = 0; di < dims_.x(); ++di) {
          int pix;
          float depth;
          if (proj.Pixel(di, &pix, &depth)) ++views_seen_[r * dims_.x() + di];
        }
      }
    }
  });
}

OccluderIntegrator::~OccluderIntegrator() = default;

Eigen::Vector3i OccluderIntegrator::IjkOf(long index) const {
  const int i = static_cast<int>(index % dims_.x());
  const long rest = index / dims_.x();
  return index_min_ + Eigen::Vector3i(i, static_cast<int>(rest % dims_.y()),
                                      static_cast<int>(rest / dims_.y()));
}

size_t OccluderIntegrator::ScratchBytes() const {
  size_t bytes = views_seen_.capacity() + scratch_->cell_terms.capacity() * sizeof(float) +
                 scratch_->sparse_index.capacity() * sizeof(long) +
                 scratch_->sparse_p.capacity() * sizeof(float) +
                 scratch_->evidence_q.capacity() * sizeof(int64_t) +
                 scratch_->has_evidence.capacity() + scratch_->reliability_q.capacity() +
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
          term = static_cast<float>(std::log(eps + (1.0 - eps) * std::exp(e - c)));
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
  map->BeginFrame(frame);
  double tree_s = 0;
  // Chunks of whole lattice rows: evidence in parallel into the chunk's buffers, then added to the
  // tree serially in lattice order (the same order for any chunk size: identical maps).
  for (long chunk_r0 = 0; chunk_r0 < rows; chunk_r0 += rows_per_chunk) {
    const long chunk_r1 = std::min(rows, chunk_r0 + rows_per_chunk);
    const long first_idx = chunk_r0 * nx;
    const long chunk_n = (chunk_r1 - chunk_r0) * nx;
    s.evidence_q.resize(chunk_n);
    s.has_evidence.assign(chunk_n, 0);
    s.reliability_q.resize(static_cast<size_t>(chunk_n) * n);
    if (any_dynamic) {
      ForRange(chunk_r1 - chunk_r0, options_.threaded, [&](long q0, long q1) {
        std::vector<RowProjector> proj(n);
        std::vector<ViewObservation> obs(n);
        std::vector<int> obs_view(n);
        // P_G at X from the sorted sparse list (indices ascend within this task).
        size_t next = static_cast<size_t>(
            std::lower_bound(s.sparse_index.begin(), s.sparse_index.end(), (chunk_r0 + q0) * nx) -
            s.sparse_index.begin());
        for (long r = chunk_r0 + q0; r < chunk_r0 + q1; ++r) {
          const int j = index_min_.y() + static_cast<int>(r % dims_.y());
          const int k = index_min_.z() + static_cast<int>(r / dims_.y());
          const Eigen::Vector3d start = Eigen::Vector3i(index_min_.x(), j, k).cast<double>() * res;
          for (int v = 0; v < n; ++v) proj[v].Start(cameras_[v], start, res);
          for (int di = 0; di < nx; ++di) {
            const long idx = r * nx + di;
            while (next < s.sparse_index.size() && s.sparse_index[next] < idx) ++next;
            if (views_seen_[idx] < options_.min_views) continue;
            const float p_here =
                next < s.sparse_index.size() && s.sparse_index[next] == idx ? s.sparse_p[next] : 0.0f;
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
              o.foreground_share = static_cast<double>(shares[v].ptr<float>()[pix]);
            }
            if (!dynamic_on_line) continue;  // eq. (10) says nothing about O here: no update
            // Eq. (10): log F_t(1) - log F_t(0), views that do not see X omitted.
            const double e = FrameEvidence(model, p_here, obs.data(), count);
            const long local = idx - first_idx;
            s.evidence_q[local] = OccluderMap::QuantizeLogOdds(e);
            s.has_evidence[local] = 1;
            uint8_t* rel = s.reliability_q.data() + static_cast<size_t>(local) * n;
            std::fill(rel, rel + n, uint8_t{0});
            for (int c = 0; c < count; ++c)  // eq. (12): per-view (1 - P_Ĝ) P_Ǧ
              rel[obs_view[c]] = static_cast<uint8_t>(255.0 * ReliabilityTerm(obs[c]) + 0.5);
          }
        }
      });
    }
    // Serial accumulation of this chunk in lattice order.
    const auto t_tree = Clock::now();
    for (long local = 0; local < chunk_n; ++local) {
      const long idx = first_idx + local;
      if (views_seen_[idx] >= options_.min_views) ++summary.inferable_voxels;
      if (!s.has_evidence[local]) continue;
      map->AddEvidence(IjkOf(idx), s.evidence_q[local], views_seen_[idx],
                       s.reliability_q.data() + static_cast<size_t>(local) * n);
      ++summary.voxels_updated;
    }
    tree_s += Since(t_tree);
  }
  summary.seconds_tree = tree_s;
  summary.seconds_evidence = Since(t1) - tree_s;
  summary.seconds_total = Since(t0);
  std::ostringstream msg;
  msg << "frame " << frame << ": " << summary.voxels_updated << " of " << summary.inferable_voxels
      << " inferable voxels updated from " << summary.dynamic_cells << " dynamic cells";
  summary.message = msg.str();
  return summary;
}

}  // namespace obscura
