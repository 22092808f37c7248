// SPDX-License-Identifier: Apache-2.0
/// @file refined_inference.cc
/// @brief Eqs. (13)-(23): per voxel and view, the walk over the dominant voxels in visibility order.
#include "obscura/multiobject/refined_inference.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace obscura::multiobject {

bool RefinedInferenceOptions::Check(std::string* error) const {
  if (!(dominant_p_max > 0.0 && dominant_p_max <= 1.0)) {
    if (error) *error = "refined.dominant_p_max must be in (0, 1]";
    return false;
  }
  if (!(exclusion_m >= 0.0)) {
    if (error) *error = "refined.exclusion_m must be >= 0";
    return false;
  }
  if (!(p_min >= 0.0 && p_min < 1.0)) {
    if (error) *error = "refined.p_min must be in [0, 1)";
    return false;
  }
  if (passes < 1) {
    if (error) *error = "refined.passes must be >= 1";
    return false;
  }
  return true;
}

namespace {
constexpr int kMaxLabels = 64;

double Exclusion(const RefinedInferenceOptions& o, double voxel_size_m) {
  return o.exclusion_m > 0 ? o.exclusion_m : 0.75 * voxel_size_m;
}

/// Posterior of one voxel from its per-view dominant voxels (get(i, idx, &terms) -> the L-1
/// entries or nullptr, and the pixel's mixed terms; idx = v * n + i).
/// The per-view terms f_i(l) are multiplied in linear space (one log per label per voxel instead
/// of one per view): every f_i(l) lies in [a, 1] relative to the pixel's largest colour
/// likelihood (a = (1 - P_d)/(|L| - 1), mixed_pixel_terms.h), so the running product is
/// renormalized by its maximum every 16 views, far from double underflow.
template <typename GetDominant>
void RefineVoxel(size_t v, const VoxelProjections& proj, const LabelDistributions& priors,
                 const RefinedInferenceOptions& o, double excl, GetDominant&& get, float* out) {
  const int L = priors.num_labels;
  const int n = proj.num_views;
  double prod[kMaxLabels], f[kMaxLabels];
  for (int l = 0; l < L; ++l) prod[l] = 1.0;
  int since_rescale = 0;
  for (int i = 0; i < n; ++i) {
    const size_t idx = v * n + i;
    if (proj.pixel[idx] < 0) continue;
    const float* t = nullptr;
    const DominantVoxel* d = get(i, idx, &t);
    if (d == nullptr) continue;
    ViewTerms(d, L, proj.depth_m[idx], t, o.dominant_p_max, excl, o.p_min, f);
    for (int l = 0; l < L; ++l) prod[l] *= f[l];  // Π_i f_i(l), eq. (20)
    if (++since_rescale == 16) {
      since_rescale = 0;
      const double mx = *std::max_element(prod, prod + L);
      for (int l = 0; l < L; ++l) prod[l] /= mx;
    }
  }
  const float* prior = priors.Row(v);
  double sum = 0;
  for (int l = 0; l < L; ++l) sum += (prod[l] *= std::max(prior[l], 1e-30f));  // p(G = l)
  for (int l = 0; l < L; ++l) out[l] = static_cast<float>(prod[l] / sum);  // eq. (20), normalized
}
}  // namespace

void ViewTerms(const DominantVoxel* dominant, int L, float depth_m, const float* T,
               double dominant_p_max, double exclusion_m, double p_min, double* f) {
  struct Entry {
    float depth;
    double p;
    int k;
  };
  Entry e[kMaxLabels];
  int ne = 0;
  for (int k = 1; k < L; ++k) {
    const DominantVoxel& dv = dominant[k - 1];
    if (dv.p < p_min || dv.p <= 0.f) continue;
    if (std::abs(dv.depth_m - depth_m) <= exclusion_m) continue;  // X's own neighbourhood
    // Prior 𝒫(G_i^k) of eq. (14), capped (see header).
    Entry x{dv.depth_m, std::min<double>(dv.p, dominant_p_max), k};
    int j = ne++;
    while (j > 0 && e[j - 1].depth > x.depth) {  // visibility order v_1 .. v_m
      e[j] = e[j - 1];
      --j;
    }
    e[j] = x;
  }
  if (ne == 0) {  // nothing else on the line: the view sees X (eq. 17)
    for (int l = 0; l < L; ++l) f[l] = T[l];
    return;
  }
  if (ne == 1) {
    // One dominant voxel k on the line: the walks below in closed form, with
    // the same operations in the same order (bit-identical; tested against the general walk).
    const double p = e[0].p, tk = T[e[0].k];
    const double front_acc = p * tk, front_trans = 1.0 - p;
    f[0] = front_acc + front_trans * T[0];  // eqs. (17), (18), (23)
    if (e[0].depth < depth_m) {             // k in front of X: every l != k sees through it (eq. 15)
      for (int l = 1; l < L; ++l) f[l] = front_acc + front_trans * T[l];
      f[e[0].k] = T[e[0].k];  // label k itself skipped
    } else {
      for (int l = 1; l < L; ++l) f[l] = T[l];  // k behind X: the view sees X
    }
    return;
  }
  // G = ∅: walk the whole line, front and back of X, ending in 𝒫_∅ (eqs. 17, 18, 23).
  double acc = 0, trans = 1;
  int front = 0;  // entries in front of X: e[0 .. front)
  for (int j = 0; j < ne; ++j) {
    if (e[j].depth < depth_m) front = j + 1;
    acc += trans * e[j].p * T[e[j].k];
    trans *= 1.0 - e[j].p;
  }
  f[0] = acc + trans * T[0];
  // G = l != ∅: the voxels in front of X, label l itself skipped (eq. 15), then X's own 𝒫_l (eq. 17).
  // Each label has at most one dominant voxel, so the walk skips nothing for a label that is not
  // among the front entries: that common walk is computed once.
  double acc_front = 0, trans_front = 1;
  bool in_front[kMaxLabels] = {};
  for (int j = 0; j < front; ++j) {
    acc_front += trans_front * e[j].p * T[e[j].k];  // eq. (23)
    trans_front *= 1.0 - e[j].p;
    in_front[e[j].k] = true;
  }
  for (int l = 1; l < L; ++l) {
    if (!in_front[l]) {
      f[l] = acc_front + trans_front * T[l];
      continue;
    }
    double a = 0, t = 1;
    for (int j = 0; j < front; ++j) {
      if (e[j].k == l) continue;
      a += t * e[j].p * T[e[j].k];  // eq. (23)
      t *= 1.0 - e[j].p;
    }
    f[l] = a + t * T[l];
  }
}

void AccumulateViewTerms(const DominantVoxel* dominant, int L, float depth_m,
                         const float* T, double dominant_p_max, double exclusion_m, double p_min,
                         double* log_f) {
  double f[kMaxLabels];
  ViewTerms(dominant, L, depth_m, T, dominant_p_max, exclusion_m, p_min, f);
  for (int l = 0; l < L; ++l) log_f[l] += std::log(f[l]);
}

namespace {
/// Buffered pass over all voxels.
void RefineBuffered(const VoxelProjections& projections, const std::vector<MixedPixelTerms>& terms,
                    const std::vector<DominantBuffer>& buffers, const LabelDistributions& priors,
                    const RefinedInferenceOptions& options, double voxel_size_m,
                    LabelDistributions* post) {
  const size_t V = priors.voxels();
  const int n = projections.num_views;
  const double excl = Exclusion(options, voxel_size_m);
  // Where the terms and buffers are laid out over the projections' roi (always, in production),
  // their rows are found by the precomputed roi index, else by the pixel index.
  std::vector<uint8_t> by_roi(n);
  for (int i = 0; i < n; ++i)
    by_roi[i] = !projections.roi_index.empty() && terms[i].roi == projections.roi[i] &&
                buffers[i].roi == projections.roi[i];
  tbb::parallel_for(tbb::blocked_range<size_t>(0, V, 2048), [&](const tbb::blocked_range<size_t>& r) {
    auto get = [&](int i, size_t idx, const float** t) -> const DominantVoxel* {
      if (by_roi[i]) {
        const size_t row = static_cast<size_t>(projections.roi_index[idx]);
        *t = terms[i].terms.data() + row * terms[i].num_labels;
        return buffers[i].entries.data() + row * (buffers[i].num_labels - 1);
      }
      const int px = projections.pixel[idx];
      *t = terms[i].AtPixel(px);
      return buffers[i].AtPixel(px);
    };
    for (size_t v = r.begin(); v != r.end(); ++v)
      RefineVoxel(v, projections, priors, options, excl, get, post->Row(v));
  });
}
}  // namespace

LabelDistributions ComputeRefinedPosteriors(const VoxelProjections& projections,
                                            const std::vector<MixedPixelTerms>& terms,
                                            const std::vector<DominantBuffer>& buffers,
                                            const LabelDistributions& priors,
                                            const RefinedInferenceOptions& options,
                                            double voxel_size_m) {
  LabelDistributions post;
  post.Resize(priors.voxels(), priors.num_labels);
  RefineBuffered(projections, terms, buffers, priors, options, voxel_size_m, &post);
  return post;
}

LabelDistributions ComputeRefinedPosteriorsIterated(const std::vector<Camera>& cameras,
                                                    const ActiveVoxels& active,
                                                    const VoxelProjections& projections,
                                                    const std::vector<MixedPixelTerms>& terms,
                                                    const LabelDistributions& coarse,
                                                    const LabelDistributions& priors,
                                                    const RefinedInferenceOptions& options,
                                                    const DominantBufferOptions& dominant_options,
                                                    std::vector<DominantBuffer>* last_buffers) {
  LabelDistributions current = coarse;
  std::vector<DominantBuffer> buffers;
  for (int pass = 0; pass < options.passes; ++pass) {
    buffers = BuildDominantBuffers(cameras, active, projections, current, dominant_options);
    current = ComputeRefinedPosteriors(projections, terms, buffers, priors, options, active.voxel_size_m);
  }
  if (last_buffers) *last_buffers = std::move(buffers);
  return current;
}

LabelDistributions ComputeRefinedPosteriorsBruteForce(
    const std::vector<Camera>& cameras, const ActiveVoxels& active,
    const VoxelProjections& projections, const std::vector<MixedPixelTerms>& terms,
    const LabelDistributions& coarse, const LabelDistributions& priors,
    const RefinedInferenceOptions& options, const DominantBufferOptions& dominant_options) {
  const int L = coarse.num_labels;
  const int n = projections.num_views;
  const size_t V = active.size();
  const float p_min = static_cast<float>(dominant_options.p_min);
  const float p_cap = static_cast<float>(dominant_options.p_cap);
  LabelDistributions post;
  post.Resize(V, L);
  const double excl = Exclusion(options, active.voxel_size_m);
  std::vector<DominantVoxel> scratch(L - 1);
  for (size_t v = 0; v < V; ++v) {
    auto get = [&](int i, size_t idx, const float** t) -> const DominantVoxel* {
      const int px = projections.pixel[idx];
      *t = terms[i].AtPixel(px);
      const int x = px % cameras[i].image_width, y = px / cameras[i].image_width;
      std::fill(scratch.begin(), scratch.end(), DominantVoxel{});
      for (size_t w = 0; w < V; ++w) {
        const float depth = projections.depth_m[w * n + i];
        if (depth <= 0.f) continue;
        if (!VoxelFootprint(cameras[i], projections.uv[w * n + i], depth, active.voxel_size_m)
                 .Contains(x, y))
          continue;
        const float* p = coarse.Row(w);
        for (int k = 1; k < L; ++k) {
          if (!(p[k] >= p_min && p[k] > 0.f)) continue;
          DominantVoxel& e = scratch[k - 1];
          const float pk = std::min(p[k], p_cap);
          if (pk > e.p || (pk == e.p && depth < e.depth_m)) e = {pk, depth};
        }
      }
      return scratch.data();
    };
    RefineVoxel(v, projections, priors, options, excl, get, post.Row(v));
  }
  return post;
}

LabelDistributions ComputeRefinedPosteriorsRayMarch(
    const std::vector<Camera>& cameras, const ActiveVoxels& active,
    const VoxelProjections& projections, const std::vector<MixedPixelTerms>& terms,
    const LabelDistributions& coarse, const LabelDistributions& priors,
    const RefinedInferenceOptions& options, const DominantBufferOptions& dominant_options,
    double step_m, double max_depth_m) {
  const int L = coarse.num_labels;
  const int n = projections.num_views;
  const size_t V = active.size();
  const double s = active.voxel_size_m;
  const float p_min = static_cast<float>(dominant_options.p_min);
  const float p_cap = static_cast<float>(dominant_options.p_cap);
  auto key = [](const Eigen::Vector3i& c) {
    return (static_cast<int64_t>(c.x() + (1 << 20)) << 42) |
           (static_cast<int64_t>(c.y() + (1 << 20)) << 21) | static_cast<int64_t>(c.z() + (1 << 20));
  };
  std::unordered_map<int64_t, size_t> index;
  index.reserve(V * 2);
  for (size_t v = 0; v < V; ++v) index.emplace(key(active.ijk[v]), v);
  LabelDistributions post;
  post.Resize(V, L);
  const double excl = Exclusion(options, s);
  std::vector<DominantVoxel> scratch(L - 1);
  for (size_t v = 0; v < V; ++v) {
    auto get = [&](int i, size_t idx, const float** t) -> const DominantVoxel* {
      const int px = projections.pixel[idx];
      *t = terms[i].AtPixel(px);
      const Camera& cam = cameras[i];
      const Ray ray = cam.PixelRay(Eigen::Vector2d(px % cam.image_width, px / cam.image_width));
      std::fill(scratch.begin(), scratch.end(), DominantVoxel{});
      const double cos_axis = cam.cam_from_world_R.row(2).dot(ray.direction_in_world);
      for (double t = step_m; t * cos_axis <= max_depth_m; t += step_m) {
        const Eigen::Vector3d x = ray.origin_in_world + t * ray.direction_in_world;
        const Eigen::Vector3i c = (x / s).array().round().cast<int>();
        auto it = index.find(key(c));
        if (it == index.end()) continue;
        const size_t w = it->second;
        const float depth = projections.depth_m[w * n + i];
        if (depth <= 0.f) continue;
        const float* p = coarse.Row(w);
        for (int k = 1; k < L; ++k) {
          if (!(p[k] >= p_min && p[k] > 0.f)) continue;
          DominantVoxel& e = scratch[k - 1];
          const float pk = std::min(p[k], p_cap);
          if (pk > e.p || (pk == e.p && depth < e.depth_m)) e = {pk, depth};
        }
      }
      return scratch.data();
    };
    RefineVoxel(v, projections, priors, options, excl, get, post.Row(v));
  }
  return post;
}

}  // namespace obscura::multiobject
