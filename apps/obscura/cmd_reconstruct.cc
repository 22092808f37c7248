// SPDX-License-Identifier: Apache-2.0
/// @file cmd_reconstruct.cc
/// @brief `obscura reconstruct <scene.yaml> --out <dir> [--frames a:b] [--dense] [--meshes]
///        [--no-occluder] [--occluder-map FILE] [--multi-object] [--resume] ...`:
///        parses options, calls RunReconstruction (pipeline/reconstruct.h), prints where the
///        results are. `--config FILE.yaml` sets any ReconstructOptions field by its key
///        (config/reconstruct.yaml, pipeline/options_fields.h); a flag given on the command line
///        overrides the file, a flag not given leaves the file's (or the struct's) value.
#include <malloc.h>

#include <fstream>
#include <iostream>
#include <iterator>

#include "command_registry.h"
#include "obscura/core/error.h"
#include "reconstruct_cli.h"
#include "obscura/core/scene.h"
#include "obscura/core/options_tree.h"
#include "obscura/pipeline/frame_selection.h"
#include "obscura/pipeline/options_fields.h"
#include "obscura/pipeline/reconstruct.h"

namespace obscura::cli {

/// Per-frame buffers (images, likelihood and evidence maps, pyramids: 0.3-11 MB each) are freed and
/// reallocated every frame. glibc serves such blocks with mmap or returns the heap top to the
/// kernel, so each frame page-faults all of them again (~7% of the CPU time on plaza). A fixed
/// mmap threshold above the largest per-frame block and a trim threshold of 256 MB keep them in the
/// heap for reuse. Process-wide, so the CLI sets it (a library should not change its host's
/// allocator); set once, before the first frame.
void KeepFreedFrameBuffersInTheHeap() {
  static const bool done = [] {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    return true;
  }();
  (void)done;
}

/// This process's command line (from /proc/self/cmdline), for run.json.
std::string CommandLine() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), out;
  for (char c : all) out += c == '\0' ? ' ' : c;
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

struct ReconstructArgs {
  std::string scene;
  std::string config;
  std::string out;
  std::string frames;
  std::string models;
  std::string fusion = "auto";
  bool dense = false;
  bool meshes = false;
  bool no_gain = false;
  bool no_masks = false;
  bool no_report = false;
  bool no_relit = false;
  int shadow_texture = -1;  // -1: the options' default
  double background_prior_frames = -1;  // < 0: the options' default
  double p_detect = 0.9;
  double prior = 0.5;
  double coarsest = 0;
  int in_flight = 2;
  int view_miss_frames = 12;
  double view_miss_max_scale = 1.0;
  double view_miss_max = 0.8;
  int report_frames = 3;
  bool no_occluder = false;
  bool no_occluder_prior = false;
  bool occluder_prior = false;
  bool occluder_prior_soft = false;
  int occluder_every = 1;
  double occluder_resolution = 0.04;
  std::string occluder_map;
  bool multi_object = false;
  int checkpoint_every = 25;
  bool resume = false;
  bool json = false;
  double memory_budget_gib = 0;
  double max_voxels = 0;
};

const std::string& SceneArg(const ReconstructArgs& a) { return a.scene; }

bool JsonArg(const ReconstructArgs& a) { return a.json; }

std::shared_ptr<ReconstructArgs> AddReconstructOptions(CLI::App* cmd, bool with_resume) {
  auto a = std::make_shared<ReconstructArgs>();
  const obscura::ReconstructOptions defaults;
  a->p_detect = defaults.evidence.sensor.p_detect;
  a->prior = defaults.evidence.sensor.p_object_prior;
  a->coarsest = defaults.hull.coarsest_voxel_size_m;
  a->in_flight = defaults.max_frames_in_flight;
  a->view_miss_frames = defaults.evidence.view_miss_sample_frames;
  a->view_miss_max_scale = defaults.evidence.view_miss.max_scale;
  a->view_miss_max = defaults.evidence.view_miss.max_p_view_miss;
  a->report_frames = defaults.report_frames;
  a->occluder_every = defaults.occluder.every;
  a->occluder_resolution = defaults.occluder.map.resolution_m;
  a->checkpoint_every = defaults.checkpoint_every;
  a->memory_budget_gib = defaults.budget.memory_budget_gib;
  a->max_voxels = defaults.budget.max_voxels;
  cmd->add_option("scene", a->scene, "scene.yaml of a dataset")->required();
  cmd->add_option("--out,-o", a->out, "Output folder")->required();
  cmd->add_option("--config", a->config,
                  "Options file: any keys of config/reconstruct.yaml (the options tree); the flags "
                  "given here override it");
  cmd->add_option("--frames", a->frames, "Frames a:b (inclusive) or a; default: the scene's frame_range");
  cmd->add_option("--models", a->models, "Background/colour model cache folder (default <out>/models)");
  cmd->add_flag("--dense", a->dense, "Evaluate every finest voxel (reference; slow, memory-hungry)");
  cmd->add_flag("--meshes", a->meshes, "Also write frames/NNNNNN/object_1.ply (iso-surface p = 0.5)");
  cmd->add_flag("--no-gain-compensation", a->no_gain, "Background path: no per-frame colour gain compensation");
  cmd->add_flag("--no-masks", a->no_masks, "Ignore the scene's masks: background subtraction");
  cmd->add_flag("--no-report", a->no_report, "Do not write report/ (contact sheet, index.html)");
  cmd->add_flag("--no-relit", a->no_relit,
                "Background path: brighter copies of the background (a static shadow the sun left) stay "
                "foreground (shadow.relit off; docs/appearance.md \"Shadows\")");
  cmd->add_option("--shadow-texture", a->shadow_texture,
                  "Background path: 1 refuses the shadow/relit explanation where the frame's texture contradicts "
                  "the background's, 0 does not (shadow.texture_gate; docs/appearance.md \"Shadows\")")
      ->check(CLI::Range(0, 1));
  cmd->add_option("--background-prior-frames", a->background_prior_frames,
                  "Background path: weight (in frames) of the variance prior of the background model, 0 = off "
                  "(background.variance_prior_frames; docs/appearance.md \"Background model\")")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fusion", a->fusion,
                  "View fusion rule: auto, independent (eq. 24 as printed), consistent, robust "
                  "(fixed p_view_miss) or adaptive (robust with the miss probability estimated per "
                  "view and image region from the sequence) (auto: adaptive, for masks and background "
                  "subtraction, also with --multi-object; docs/reconstruct.md)")
      ->capture_default_str();
  cmd->add_option("--view-miss-frames", a->view_miss_frames,
                  "Adaptive fusion: frames of the scene's frame_range (evenly spaced) that the per-view "
                  "miss estimate learns from (>= 1; more frames cover more image regions, ~1 s each)")
      ->capture_default_str();
  cmd->add_option("--view-miss-max-scale", a->view_miss_max_scale,
                  "Adaptive fusion: largest scale λ of the estimated ε map that the reprojection check tries (> 0)")
      ->capture_default_str();
  cmd->add_option("--view-miss-max", a->view_miss_max,
                  "Adaptive fusion: upper clamp of every estimated ε (a view is never ignored completely; < 1)")
      ->capture_default_str();
  cmd->add_option("--p-detect", a->p_detect, "Silhouette sensor P_d, in (0.5, 1)")->capture_default_str();
  cmd->add_option("--prior", a->prior, "Voxel prior p(G = 1), in (0, 1)")->capture_default_str();
  cmd->add_option("--coarsest-voxel", a->coarsest, "Coarsest cell size of the sparse hull, metres")->capture_default_str();
  cmd->add_option("--frames-in-flight", a->in_flight, "Frames processed concurrently (>= 1)")->capture_default_str();
  cmd->add_option("--report-frames", a->report_frames, "Frames in the contact sheet (>= 1)")->capture_default_str();
  cmd->add_flag("--no-occluder", a->no_occluder, "No static-occluder map (method part A only)");
  auto* prior_on = cmd->add_flag("--occluder-prior", a->occluder_prior,
                                 "Use the occluder map in the hull (Sect. 3.1.6; the default, see docs/reconstruct.md)");
  cmd->add_flag("--occluder-prior-soft", a->occluder_prior_soft,
                "With --occluder-prior: weight each reliable voxel's p(O) by (R - 0.8) / 0.2 (docs/occluder.md)");
  cmd->add_flag("--no-occluder-prior", a->no_occluder_prior,
                "Accumulate the occluder map but do not use it in the hull")
      ->excludes(prior_on);
  cmd->add_option("--occluder-every", a->occluder_every, "Update the occluder map on frames t with t % K == 0")
      ->capture_default_str();
  cmd->add_option("--occluder-resolution", a->occluder_resolution, "Occluder voxel edge, metres (new maps)")
      ->capture_default_str();
  cmd->add_option("--occluder-map", a->occluder_map,
                  "Continue the accumulation of a saved occluder.ot (frames must not overlap)");
  cmd->add_flag("--multi-object", a->multi_object,
                "Labels 1..m and U, tracking, discovery (Algorithm 1); needs the scene's background");
  cmd->add_option("--checkpoint-every", a->checkpoint_every,
                  "Write checkpoint/ every N frames (0: never)")->capture_default_str();
  cmd->add_option("--memory-budget", a->memory_budget_gib,
                  "Refuse a job whose worst-case memory estimate exceeds this many GiB (0: the physical memory)")
      ->capture_default_str();
  cmd->add_option("--max-voxels", a->max_voxels, "Refuse a finest lattice with more voxels (0: no limit)")
      ->capture_default_str();
  if (with_resume)
    cmd->add_flag("--resume", a->resume, "Continue after the last checkpoint in <out>/checkpoint (same options)");
  cmd->add_flag("--json", a->json, "Print the run.json document instead of the text summary");
  return a;
}

obscura::ReconstructOptions ToReconstructOptions(const ReconstructArgs& args, const CLI::App& cmd,
                                                 [[maybe_unused]] const obscura::Scene& scene) {
  const ReconstructArgs* a = &args;
  obscura::ReconstructOptions o;
  nlohmann::json file_tree = nlohmann::json::object();
  if (!a->config.empty()) {
    file_tree = obscura::LoadYamlTree(a->config);
    obscura::ApplyOptionsTree(file_tree, &o, a->config);
  }
  // A flag overrides the file only when it is given.
  auto given = [&cmd](const char* flag) {  // `batch` has no --resume
    const CLI::Option* option = cmd.get_option_no_throw(flag);
    return option != nullptr && option->count() > 0;
  };
  o.out_dir = a->out;
  if (given("--frames")) o.frames = obscura::ParseFrameRange(a->frames);
  if (given("--models")) o.models_dir = a->models;
  if (given("--dense")) o.hull.dense = a->dense;
  if (given("--meshes")) o.meshes = a->meshes;
  if (given("--no-gain-compensation")) o.evidence.compensation.enabled = !a->no_gain;
  if (given("--no-relit")) o.evidence.shadow.relit = !a->no_relit;
  if (given("--shadow-texture")) o.evidence.shadow.texture_gate = a->shadow_texture == 1;
  if (given("--background-prior-frames"))
    o.appearance.background.variance_prior_frames = a->background_prior_frames;
  if (given("--no-masks")) o.use_masks = !a->no_masks;
  if (given("--no-report")) o.report = !a->no_report;
  if (given("--p-detect")) o.evidence.sensor.p_detect = a->p_detect;
  if (given("--view-miss-frames")) o.evidence.view_miss_sample_frames = a->view_miss_frames;
  if (given("--view-miss-max-scale")) o.evidence.view_miss.max_scale = a->view_miss_max_scale;
  if (given("--view-miss-max")) o.evidence.view_miss.max_p_view_miss = a->view_miss_max;
  // auto: adaptive for every evidence source (docs/reconstruct.md, "Fusion rule"): masks and
  // background subtraction alike miss people in some views (unknown occluders cut them, the
  // segmentation misses them), how often depends on the view and the image region, so both are a
  // sensor with rates estimated from the data (robust fusion with ε per view and region), not a
  // veto (issue #20: with consistent fusion a mask cut by an occluder removed the person, and no
  // occluder evidence could arise). The multi-object stage labels only voxels of this hull, so it
  // gets the same rule (docs/multiobject.md, "Session 7: where the ghost voxels are").
  // A file that sets evidence.sensor.fusion or evidence.estimate_view_miss keeps its rule unless
  // --fusion is given.
  const nlohmann::json& file_evidence = file_tree.is_object() && file_tree.contains("evidence") ? file_tree["evidence"] : nlohmann::json();
  const bool file_sets_fusion =
      file_evidence.is_object() && (file_evidence.contains("estimate_view_miss") ||
                                    (file_evidence.contains("sensor") && file_evidence["sensor"].is_object() &&
                                     file_evidence["sensor"].contains("fusion")));
  if (given("--fusion") || !file_sets_fusion) {
    std::string fusion = a->fusion != "auto" ? a->fusion : "adaptive";
    o.evidence.estimate_view_miss = fusion == "adaptive";
    if (fusion == "adaptive") fusion = "robust";
    if (!obscura::ParseViewFusion(fusion, &o.evidence.sensor.fusion))
      throw obscura::UsageError("--fusion '" + a->fusion +
                                "': expected 'auto', 'independent', 'consistent', 'robust' or 'adaptive'");
  }
  if (given("--prior")) {
    o.evidence.sensor.p_object_prior = a->prior;
    o.hull.p_object_prior = a->prior;
  }
  if (given("--coarsest-voxel")) o.hull.coarsest_voxel_size_m = a->coarsest;
  if (given("--frames-in-flight")) o.max_frames_in_flight = a->in_flight;
  if (given("--report-frames")) o.report_frames = a->report_frames;
  if (given("--no-occluder")) o.occluder.enabled = !a->no_occluder;
  if (given("--occluder-prior")) o.occluder.use_prior = true;
  if (given("--no-occluder-prior")) o.occluder.use_prior = false;
  if (given("--occluder-prior-soft")) o.occluder.prior.soft_reliability = a->occluder_prior_soft;
  if (given("--occluder-every")) o.occluder.every = a->occluder_every;
  if (given("--occluder-resolution")) o.occluder.map.resolution_m = a->occluder_resolution;
  if (given("--occluder-map")) o.occluder.continue_from = a->occluder_map;
  if (given("--multi-object")) o.multi_object.enabled = a->multi_object;
  if (given("--checkpoint-every")) o.checkpoint_every = a->checkpoint_every;
  if (given("--resume")) o.resume = a->resume;
  if (given("--memory-budget")) o.budget.memory_budget_gib = a->memory_budget_gib;
  if (given("--max-voxels")) o.budget.max_voxels = a->max_voxels;
  return o;
}

void PrintReconstructSummary(const obscura::ReconstructSummary& s, bool json) {
  if (json) {
    std::cout << s.json.dump(2) << "\n";
    return;
  }
  std::cout << "reconstructed frames " << s.frames.first << ".." << s.frames.last << " ("
            << s.per_frame.size() << " frames, silhouettes from " << s.evidence_source << ") in "
            << s.total_s << " s; per frame (median) " << s.per_frame_median_s << " s; peak RSS "
            << s.peak_rss_mb << " MB\n";
  for (const auto& w : s.warnings) std::cout << "warning: " << w << "\n";
  std::cout << "run.json:      " << s.run_json.string() << "\n";
  if (s.resumed_after_frame >= 0) std::cout << "resumed after frame " << s.resumed_after_frame << "\n";
  for (const auto& f : s.occluder_files) std::cout << "occluder:      " << f.string() << "\n";
  if (!s.tracks_csv.empty()) std::cout << "tracks:        " << s.tracks_csv.string() << "\n";
  if (!s.contact_sheet.empty()) {
    std::cout << "contact sheet: " << s.contact_sheet.string() << "\n";
    std::cout << "report:        " << s.report_index.string() << "\n";
  }
}

}  // namespace obscura::cli

namespace {

void SetupReconstruct(CLI::App& root) {
  auto* cmd = root.add_subcommand("reconstruct", "Reconstruct a scene: per-frame probabilistic visual hull, static occluder map, optionally several labelled people (docs/reconstruct.md)");
  auto a = obscura::cli::AddReconstructOptions(cmd, /*with_resume=*/true);
  cmd->callback([a, cmd] {
    const obscura::Scene scene = obscura::LoadScene(obscura::cli::SceneArg(*a));
    const obscura::ReconstructOptions o = obscura::cli::ToReconstructOptions(*a, *cmd, scene);
    obscura::cli::KeepFreedFrameBuffersInTheHeap();
    obscura::cli::PrintReconstructSummary(obscura::RunReconstruction(scene, o, obscura::cli::CommandLine()),
                                          obscura::cli::JsonArg(*a));
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupReconstruct);
