// SPDX-License-Identifier: Apache-2.0
/// @file multi_object_tracker.cc
/// @brief Algorithm 1: coarse -> new objects -> refined -> occluder hook -> localization.
#include "obscura/multiobject/multi_object_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "obscura/appearance/background_model.h"
#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/core/error.h"
#include "obscura/core/options_error.h"
#include <spdlog/spdlog.h>

namespace obscura::multiobject {

bool MultiObjectOptions::Check(std::string* error) const {
  if (!sensor.Check(error) || !prior.Check(error) || !dominant.Check(error) ||
      !refined.Check(error) || !localization.Check(error) || !discovery.Check(error) ||
      !appearance.Check(error) || !blocks.Check(error))
    return false;
  HullOptions h = hull;
  h.p_object_prior = prior.p_dynamic;
  if (!h.Check(error)) return false;
  if (!(p_active > 0 && p_active < 1)) {
    if (error) *error = "p_active must be in (0, 1)";
    return false;
  }
  if (!(decided_empty_p > 0 && decided_empty_p <= 1)) {
    if (error) *error = "decided_empty_p must be in (0, 1]";
    return false;
  }
  if (!(p_min_stored >= 0 && p_min_stored < 1)) {
    if (error) *error = "p_min_stored must be in [0, 1)";
    return false;
  }
  return true;
}

namespace {
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

MultiObjectTracker::MultiObjectTracker(std::vector<Camera> cameras, const VolumeSpec& volume,
                                       const MultiObjectOptions& options)
    : cameras_(std::move(cameras)), volume_(volume), options_(options),
      discovery_(volume, options.discovery) {
  CheckOptions(options_, "multiobject options");
  if (cameras_.empty()) throw InputError("multiobject: no cameras");
  for (const Camera& c : cameras_) c.Validate("multiobject tracker");
}

void MultiObjectTracker::AddObject(int label, std::vector<ColorGmm> models_per_view) {
  if (models_per_view.size() != cameras_.size())
    throw InputError("multiobject: object " + std::to_string(label) + " has " +
                     std::to_string(models_per_view.size()) + " colour models, expected one per camera (" +
                     std::to_string(cameras_.size()) + ")");
  for (const Object& o : objects_)
    if (o.label == label) throw InputError("multiobject: object label " + std::to_string(label) + " added twice");
  if (label <= 0) throw InputError("multiobject: object labels must be >= 1");
  Object o;
  o.label = label;
  o.models = std::move(models_per_view);
  objects_.push_back(std::move(o));
}

MultiObjectFrameResult MultiObjectTracker::ProcessFrame(const MultiObjectFrameInput& in) {
  const auto t_total = Clock::now();
  const int n = static_cast<int>(cameras_.size());
  if (static_cast<int>(in.bgr.size()) != n || static_cast<int>(in.log_background.size()) != n)
    throw InputError("multiobject: frame " + std::to_string(in.frame) + " needs one image and one background map per camera");
  for (int i = 0; i < n; ++i) {
    const cv::Size size(cameras_[i].image_width, cameras_[i].image_height);
    if (in.bgr[i].type() != CV_8UC3 || in.bgr[i].size() != size || in.log_background[i].type() != CV_32FC1 ||
        in.log_background[i].size() != size)
      throw InputError("multiobject: frame " + std::to_string(in.frame) + ", camera " + cameras_[i].name +
                       ": expected an 8UC3 image and a CV_32FC1 log L_∅ map of " +
                       std::to_string(size.width) + "x" + std::to_string(size.height));
  }
  MultiObjectFrameResult r;
  r.frame = in.frame;
  r.time_s = in.time_s;

  // 0. Active voxels from the single-label hull.
  auto t0 = Clock::now();
  if (in.active != nullptr) {
    r.active = *in.active;
  } else {
    openvdb::FloatGrid::ConstPtr hull = in.hull;
    if (!hull) {
      SilhouetteSensorOptions sensor;
      sensor.p_detect = options_.sensor.p_detect;
      sensor.p_object_prior = options_.prior.p_dynamic;
      std::vector<cv::Mat> evidence(n);
      for (int i = 0; i < n; ++i) {
        const cv::Mat log_u(in.log_background[i].size(), CV_32FC1, cv::Scalar(kLogUniformColorDensity));
        evidence[i] = EvidenceFromLogLikelihoods(in.log_background[i], log_u, sensor);
      }
      HullOptions h = options_.hull;
      h.p_object_prior = options_.prior.p_dynamic;
      hull = ComputeProbabilisticHull(cameras_, evidence, volume_, h).p_object;
    }
    r.active = ActiveVoxelsFromGrid(*hull, options_.p_active, volume_.voxel_size_m);
  }
  r.timing.hull_s = Since(t0);
  t0 = Clock::now();
  // Coarse-to-fine (block_inference.h): the inference runs on 2x2x2 blocks first; `all_active`
  // keeps every active voxel, r.active becomes the voxels kept after the block decision.
  const bool use_blocks = options_.blocks.enabled;
  const ActiveVoxels all_active = use_blocks ? r.active : ActiveVoxels{};
  VoxelBlocks blocks;
  VoxelProjections block_proj;
  VoxelProjections proj;
  std::vector<cv::Rect> term_roi;  // per view: where the colour maps and mixed terms are computed
  if (use_blocks) {
    blocks = GroupIntoBlocks(all_active);
    block_proj = ProjectVoxels(cameras_, blocks.blocks);
    term_roi = VoxelRegionsAroundBlocks(cameras_, block_proj, volume_.voxel_size_m);
    SetRegionsOfInterest(cameras_, term_roi, &block_proj);
  } else {
    proj = ProjectVoxels(cameras_, r.active);
    term_roi = proj.roi;
  }
  r.timing.hull_s += Since(t0);

  // Object colour log-likelihood maps, inside each view's region of interest only.
  std::vector<std::vector<cv::Mat>> log_objects(n);  // [view][object]
  auto compute_object_maps = [&](size_t first_object) {
    const auto tm = Clock::now();
    for (int i = 0; i < n; ++i) {
      const cv::Rect roi = term_roi[i];
      log_objects[i].resize(first_object);
      for (size_t k = first_object; k < objects_.size(); ++k) {
        cv::Mat map(in.bgr[i].size(), CV_32FC1);
        if (roi.area() > 0) objects_[k].models[i].LogLikelihood(in.bgr[i](roi)).copyTo(map(roi));
        log_objects[i].push_back(map);
      }
    }
    r.timing.color_maps_s += Since(tm);
  };
  std::vector<MixedPixelTerms> terms(n);
  std::vector<DominantBuffer> buffers;
  auto compute_terms = [&]() {
    for (int i = 0; i < n; ++i)
      terms[i] = ComputeMixedPixelTerms(in.log_background[i], log_objects[i], kLogUniformColorDensity,
                                        term_roi[i], options_.sensor);
  };
  // Refinement passes (eqs. 13-23, RefinedInferenceOptions::passes) over `act`, with voxels decided
  // empty leaving the active set (MultiObjectOptions::decided_empty_p) after every pass but the
  // last. `keep_index` (optional) tracks the surviving rows' indices into the original set, and
  // `dropped_rows` (optional, rows of the original set) receives each dropped row's posterior.
  auto refine_passes = [&](ActiveVoxels& act, VoxelProjections& pj, LabelDistributions& coarse,
                           LabelDistributions& priors, LabelDistributions& post,
                           std::vector<uint32_t>* keep_index, LabelDistributions* dropped_rows,
                           double* buffer_s) {
    auto drop_decided = [&](const LabelDistributions& decided_by) {
      if (options_.decided_empty_p >= 1) return;
      std::vector<uint32_t> keep;
      keep.reserve(act.size());
      for (size_t v = 0; v < act.size(); ++v)
        if (decided_by.Row(v)[0] < options_.decided_empty_p) keep.push_back(static_cast<uint32_t>(v));
      if (keep.size() == act.size()) return;
      if (!use_blocks) r.decided_empty_voxels += act.size() - keep.size();
      if (keep_index && dropped_rows) {
        const int L = decided_by.num_labels;
        for (size_t v = 0, j = 0; v < act.size(); ++v) {
          if (j < keep.size() && keep[j] == v) {
            ++j;
            continue;
          }
          std::copy_n(decided_by.Row(v), L, dropped_rows->Row((*keep_index)[v]));
        }
      }
      act = SelectVoxels(act, keep);
      pj = SelectProjections(pj, keep);
      coarse = SelectRows(coarse, keep);
      if (post.num_labels == coarse.num_labels) post = SelectRows(post, keep);
      priors = SelectRows(priors, keep);
      if (keep_index)
        for (uint32_t& k : keep) k = (*keep_index)[k];
      if (keep_index) *keep_index = std::move(keep);
    };
    post = LabelDistributions{};
    const auto td0 = Clock::now();
    drop_decided(coarse);
    *buffer_s += Since(td0);
    const RefinedInferenceOptions& refined = options_.refined;
    for (int pass = 0; pass < refined.passes; ++pass) {
      const auto tb = Clock::now();
      BuildDominantBuffersInto(cameras_, act, pj, pass == 0 ? coarse : post, options_.dominant, &buffers);
      *buffer_s += Since(tb);
      r.timing.splat_s += Since(tb);
      post = ComputeRefinedPosteriors(pj, terms, buffers, priors, refined, act.voxel_size_m);
      r.refined_evaluations += act.size();
      if (pass + 1 < refined.passes) {
        const auto td = Clock::now();
        drop_decided(post);
        *buffer_s += Since(td);
      }
    }
  };
  auto run_inference = [&]() {
    ++r.inference_passes;
    auto t = Clock::now();
    compute_terms();
    r.timing.likelihoods_s += Since(t);
    t = Clock::now();
    std::vector<ObjectPriorState> states;
    for (const Object& o : objects_) states.push_back(o.prior);
    const ActiveVoxels& eval_set = use_blocks ? blocks.blocks : r.active;
    const VoxelProjections& eval_proj = use_blocks ? block_proj : proj;
    const LabelDistributions priors = ComputeLabelPriors(eval_set, states, options_.prior);
    LabelDistributions coarse = ComputeCoarsePosteriors(eval_proj, terms, priors);  // eq. (24)
    // Sect. 4.1-4.2: labels without a location from the previous frame (first frame, new or lost
    // labels) are localized from the coarse result, which gives the refined inference its p(G).
    bool relocalized = false;
    {
      const ActiveVoxels& voxels = use_blocks ? all_active : r.active;
      LabelDistributions voxel_coarse;
      for (size_t k = 0; k < objects_.size(); ++k) {
        if (states[k].localized) continue;
        if (use_blocks && voxel_coarse.num_labels == 0) {
          std::vector<uint32_t> all(voxels.size());
          for (size_t v = 0; v < all.size(); ++v) all[v] = static_cast<uint32_t>(v);
          voxel_coarse = BlockRowsToVoxels(coarse, blocks.block_of, all);
        }
        const Localization loc = LocalizeLabel(voxels, use_blocks ? voxel_coarse : coarse,
                                               static_cast<int>(k) + 1, options_.localization);
        if (loc.present) {
          states[k] = {true, loc.xy_m};
          relocalized = true;
        }
      }
    }
    LabelDistributions refined_priors =
        relocalized ? ComputeLabelPriors(eval_set, states, options_.prior) : priors;
    r.timing.coarse_s += Since(t);
    t = Clock::now();
    double buffer_s = 0, projection_s = 0;
    if (!use_blocks) {
      r.refined = LabelDistributions{};
      r.coarse = std::move(coarse);
      refine_passes(r.active, proj, r.coarse, refined_priors, r.refined, nullptr, nullptr, &buffer_s);
    } else {
      // Blocks: the passes on the blocks, with the decided ones' last posterior kept.
      const int L = coarse.num_labels;
      LabelDistributions block_post = coarse;  // rows of every block
      {
        ActiveVoxels act = blocks.blocks;
        VoxelProjections pj = block_proj;
        LabelDistributions c = coarse, post;
        std::vector<uint32_t> alive(act.size());
        for (size_t b = 0; b < alive.size(); ++b) alive[b] = static_cast<uint32_t>(b);
        // A block decided empty after the coarse inference or a pass keeps its posterior of then
        // (p(∅) >= decided_empty_p), written to block_post by the drop; the others get the last pass.
        refine_passes(act, pj, c, refined_priors, post, &alive, &block_post, &buffer_s);
        for (size_t j = 0; j < alive.size(); ++j)
          std::copy_n(post.Row(j), L, block_post.Row(alive[j]));
      }
      const std::vector<uint8_t> settled =
          SettledBlocks(blocks.blocks, block_post, options_.blocks.settled_p);
      std::vector<uint32_t> keep, fine;  // voxels kept; indices into keep of the unsettled ones
      keep.reserve(all_active.size());
      for (size_t v = 0; v < all_active.size(); ++v) {
        const uint32_t b = blocks.block_of[v];
        const float* row = block_post.Row(b);
        const bool settled_empty = settled[b] && row[0] >= row[std::max_element(row, row + L) - row];
        if (settled_empty) continue;
        if (!settled[b]) fine.push_back(static_cast<uint32_t>(keep.size()));
        keep.push_back(static_cast<uint32_t>(v));
      }
      r.block_evaluations = r.refined_evaluations;
      r.decided_empty_voxels = all_active.size() - keep.size();
      r.active = SelectVoxels(all_active, keep);
      r.coarse = BlockRowsToVoxels(coarse, blocks.block_of, keep);
      r.refined = BlockRowsToVoxels(block_post, blocks.block_of, keep);
      const auto tp = Clock::now();
      proj = ProjectVoxels(cameras_, r.active);  // only the kept voxels are projected
      if (!SetRegionsOfInterest(cameras_, term_roi, &proj)) {
        // A voxel footprint outside the blocks' regions (strong distortion): grow the regions and
        // recompute the maps and terms there (rare; correctness over speed).
        for (int i = 0; i < n; ++i) term_roi[i] |= proj.roi[i];
        compute_object_maps(0);
        compute_terms();
        SetRegionsOfInterest(cameras_, term_roi, &proj);
        SetRegionsOfInterest(cameras_, term_roi, &block_proj);  // for a second inference (discovery)
      }
      projection_s = Since(tp);
      // Voxel resolution at the unsettled blocks (label and silhouette boundaries, uncertain).
      const ActiveVoxels fine_active = SelectVoxels(r.active, fine);
      const VoxelProjections fine_proj = SelectProjections(proj, fine);
      const LabelDistributions fine_priors = ComputeLabelPriors(fine_active, states, options_.prior);
      for (int pass = 0; pass < options_.blocks.fine_passes; ++pass) {
        const auto tb = Clock::now();
        BuildDominantBuffersInto(cameras_, r.active, proj, r.refined, options_.dominant, &buffers);
        buffer_s += Since(tb);
        r.timing.splat_s += Since(tb);
        const LabelDistributions post = ComputeRefinedPosteriors(fine_proj, terms, buffers, fine_priors,
                                                                 options_.refined, r.active.voxel_size_m);
        r.refined_evaluations += fine.size();
        for (size_t j = 0; j < fine.size(); ++j) std::copy_n(post.Row(j), L, r.refined.Row(fine[j]));
      }
      r.fine_voxels = fine.size();
    }
    r.timing.buffers_s += buffer_s;
    r.timing.hull_s += projection_s;
    r.timing.refined_s += Since(t) - buffer_s - projection_s;
  };
  t0 = Clock::now();
  compute_object_maps(0);
  r.timing.likelihoods_s += Since(t0);
  run_inference();

  // 5. New objects from U (Sect. 4.3).
  if (options_.discover) {
    t0 = Clock::now();
    const int u_index = static_cast<int>(objects_.size()) + 1;
    const std::vector<LabelComponent> comps =
        FindLabelComponents(r.active, r.refined, u_index, options_.discovery.p_label);
    const size_t objects_before = objects_.size();
    std::vector<int> object_labels;
    for (int k = 1; k <= static_cast<int>(objects_before); ++k) object_labels.push_back(k);
    // People present at the run's start (issue 22) are all U: the other U components occlude a
    // component's pixels too (criterion 2b and its training pixels).
    auto start_samples = [&](int c) {
      std::vector<size_t> others;
      for (size_t j = 0; j < comps.size(); ++j)
        if (static_cast<int>(j) != c) others.insert(others.end(), comps[j].voxels.begin(), comps[j].voxels.end());
      return CollectUnoccludedSamples(cameras_, r.active, proj, comps[c], buffers, object_labels, in.bgr,
                                      in.log_background, kLogUniformColorDensity, options_.appearance, &others);
    };
    std::vector<bool> from_start;
    const std::vector<int> ready = discovery_.Update(
        in.frame, comps, [&](int c) { return MeanColours(start_samples(c)); }, &from_start);
    bool changed = false;
    for (size_t j = 0; j < ready.size(); ++j) {
      const int c = ready[j];
      const std::vector<cv::Mat> samples =
          from_start[j] ? start_samples(c)
                        : CollectUnoccludedSamples(cameras_, r.active, proj, comps[c], buffers, object_labels,
                                                   in.bgr, in.log_background, kLogUniformColorDensity,
                                                   options_.appearance);
      // Re-identification among the labels that are not present (lost or never seen).
      int best = -1;
      double best_ratio = options_.appearance.reid_min_log_ratio;
      for (size_t k = 0; k < objects_before; ++k) {
        if (objects_[k].present) continue;
        const double ratio = MeanLogRatioToUniform(objects_[k].models, samples, kLogUniformColorDensity);
        if (ratio >= best_ratio) {
          best_ratio = ratio;
          best = static_cast<int>(k);
        }
      }
      if (best >= 0) {
        objects_[best].prior = {true, comps[c].centroid_xy_m};
        r.reidentified_labels.push_back(objects_[best].label);
        changed = true;
        spdlog::info("frame {}: U blob re-identified as label {} (mean log ratio {:.2f})", in.frame,
                         objects_[best].label, best_ratio);
        continue;
      }
      int label = 1;
      for (const Object& o : objects_) label = std::max(label, o.label + 1);
      Object o;
      o.label = label;
      o.models = TrainViewModels(samples, cameras_, label, options_.appearance);
      o.prior = {true, comps[c].centroid_xy_m};
      objects_.push_back(std::move(o));
      r.new_labels.push_back(label);
      changed = true;
      spdlog::info("frame {}: new object label {} from U ({:.3f} m3{})", in.frame, label, comps[c].volume_m3,
                   from_start[j] ? ", present at the run's start" : "");
    }
    r.timing.discovery_s += Since(t0);
    if (changed) {
      t0 = Clock::now();
      compute_object_maps(objects_before);
      r.timing.likelihoods_s += Since(t0);
      run_inference();  // redo coarse and refined with the new label set (Algorithm 1)
    }
  }

  // 6. Occluder update hook.
  if (occluder_hook_) {
    OccluderUpdateContext ctx;
    ctx.frame = in.frame;
    ctx.cameras = &cameras_;
    ctx.active = &r.active;
    ctx.projections = &proj;
    ctx.refined = &r.refined;
    ctx.buffers = &buffers;
    occluder_hook_(ctx);
  }

  // 7. Localization and priors for the next frame (Sect. 4.2).
  t0 = Clock::now();
  for (size_t k = 0; k < objects_.size(); ++k) {
    Object& o = objects_[k];
    r.label_ids.push_back(o.label);
    const Localization loc = LocalizeLabel(r.active, r.refined, static_cast<int>(k) + 1, options_.localization);
    o.present = loc.present;
    if (loc.present) {
      o.prior = {true, loc.xy_m};
      o.last_xyz = Eigen::Vector3d(loc.xy_m.x(), loc.xy_m.y(), loc.z_m);
    } else {
      o.prior.localized = false;  // lost: no cylinder, it may come back anywhere
    }
    TrackRecord t;
    t.frame = in.frame;
    t.label = o.label;
    t.x_m = o.last_xyz.x();
    t.y_m = o.last_xyz.y();
    t.z_m = o.last_xyz.z();
    t.volume_m3 = loc.volume_m3;
    const bool is_new = std::find(r.new_labels.begin(), r.new_labels.end(), o.label) != r.new_labels.end();
    t.state = is_new ? "new" : (loc.present ? "tracked" : "lost");
    r.tracks.push_back(t);
  }
  // A label that localization finds absent this frame (volume < localization.min_volume_m3,
  // tracks.csv "lost") has no object here: its stray posterior mass (an unlocalized label may take
  // a few voxels anywhere) is unidentified-object mass and goes to U, so that the output grids
  // agree with tracks.csv. Done after the occluder hook and discovery, which saw the inference as it is.
  if (options_.absent_labels_to_unknown) {
    std::vector<int> absent;
    for (size_t k = 0; k < objects_.size(); ++k)
      if (!objects_[k].present) absent.push_back(static_cast<int>(k) + 1);
    const int L = r.refined.num_labels, u = L - 1;
    if (!absent.empty() && L == static_cast<int>(objects_.size()) + 2) {
      for (size_t v = 0; v < r.refined.voxels(); ++v) {
        float* p = r.refined.Row(v);
        const int argmax = static_cast<int>(std::max_element(p, p + L) - p);
        for (int k : absent) {
          r.absent_label_voxels += argmax == k;
          p[u] += p[k];
          p[k] = 0.f;
        }
      }
    }
  }
  r.timing.localization_s = Since(t0);
  r.timing.total_s = Since(t_total);
  return r;
}

}  // namespace obscura::multiobject
