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

void NormalizeLog(const double* log_p, int L, float* out) {
  double mx = log_p[0];
  for (int l = 1; l < L; ++l) mx = std::max(mx, log_p[l]);
  double sum = 0;
  for (int l = 0; l < L; ++l) sum += std::exp(log_p[l] - mx);
  for (int l = 0; l < L; ++l) out[l] = static_cast<float>(std::exp(log_p[l] - mx) / sum);
}

/// Posterior of one voxel from its per-view dominant voxels (get(i) -> L-1 entries or nullptr).
template <typename GetDominant>
void RefineVoxel(size_t v, const VoxelProjections& proj, const std::vector<MixedPixelTerms>& terms,
                 const LabelDistributions& priors, const RefinedInferenceOptions& o, double excl,
                 GetDominant&& get, float* out) {
  const int L = priors.num_labels;
  const int n = proj.num_views;
  double log_f[kMaxLabels];
  const float* prior = priors.Row(v);
  for (int l = 0; l < L; ++l) log_f[l] = std::log(std::max(prior[l], 1e-30f));  // p(G = l)
  for (int i = 0; i < n; ++i) {
    const int px = proj.pixel[v * n + i];
    if (px < 0) continue;
    const DominantVoxel* d = get(i, px);
    if (d == nullptr) continue;
    AccumulateViewTerms(d, L, proj.depth_m[v * n + i], terms[i].AtPixel(px), o.dominant_p_max,
                        excl, o.p_min, log_f);
  }
  NormalizeLog(log_f, L, out);  // eq. (20)
}
}  // namespace

void AccumulateViewTerms(const DominantVoxel* dominant, int L, float depth_m,
                         const float* T, double dominant_p_max, double exclusion_m, double p_min,
                         double* log_f) {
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
  // G = ∅: walk the whole line, front and back of X, ending in 𝒫_∅ (eqs. 17, 18, 23).
  {
    double acc = 0, trans = 1;
    for (int j = 0; j < ne; ++j) {
      acc += trans * e[j].p * T[e[j].k];
      trans *= 1.0 - e[j].p;
    }
    log_f[0] += std::log(acc + trans * T[0]);
  }
  // G = l != ∅: the voxels in front of X, label l itself skipped (eq. 15), then X's own 𝒫_l (eq. 17).
  for (int l = 1; l < L; ++l) {
    double acc = 0, trans = 1;
    for (int j = 0; j < ne && e[j].depth < depth_m; ++j) {
      if (e[j].k == l) continue;
      acc += trans * e[j].p * T[e[j].k];  // eq. (23)
      trans *= 1.0 - e[j].p;
    }
    log_f[l] += std::log(acc + trans * T[l]);
  }
}

LabelDistributions ComputeRefinedPosteriors(const VoxelProjections& projections,
                                            const std::vector<MixedPixelTerms>& terms,
                                            const std::vector<DominantBuffer>& buffers,
                                            const LabelDistributions& priors,
                                            const RefinedInferenceOptions& options,
                                            double voxel_size_m) {
  const size_t V = priors.voxels();
  LabelDistributions post;
  post.Resize(V, priors.num_labels);
  const double excl = Exclusion(options, voxel_size_m);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, V, 2048), [&](const tbb::blocked_range<size_t>& r) {
    auto get = [&](int i, int px) { return buffers[i].AtPixel(px); };
    for (size_t v = r.begin(); v != r.end(); ++v)
      RefineVoxel(v, projections, terms, priors, options, excl, get, post.Row(v));
  });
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
  LabelDistributions post;
  post.Resize(V, L);
  const double excl = Exclusion(options, active.voxel_size_m);
  std::vector<DominantVoxel> scratch(L - 1);
  for (size_t v = 0; v < V; ++v) {
    auto get = [&](int i, int px) -> const DominantVoxel* {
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
          if (p[k] > e.p || (p[k] == e.p && depth < e.depth_m)) e = {p[k], depth};
        }
      }
      return scratch.data();
    };
    RefineVoxel(v, projections, terms, priors, options, excl, get, post.Row(v));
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
    auto get = [&](int i, int px) -> const DominantVoxel* {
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
          if (p[k] > e.p || (p[k] == e.p && depth < e.depth_m)) e = {p[k], depth};
        }
      }
      return scratch.data();
    };
    RefineVoxel(v, projections, terms, priors, options, excl, get, post.Row(v));
  }
  return post;
}

}  // namespace obscura::multiobject
