// SPDX-License-Identifier: Apache-2.0
/// @file multi_object_stage.cc
/// @brief The multi-object stage of `obscura reconstruct` (Algorithm 1 per frame): known objects'
///        colour models from the appearance store, MultiObjectTracker::ProcessFrame, and the
///        conversion to the output contract (dynamic.vdb grids, tracks.csv rows, run.json summary).
#include "obscura/pipeline/multi_object_stage.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/core/options_error.h"

namespace obscura {

bool MultiObjectStageOptions::Check(std::string* error) const {
  if (!(label_threshold > 0 && label_threshold < 1)) {
    if (error) *error = "label_threshold must be in (0, 1)";
    return false;
  }
  if (!store.Check(error)) return false;
  return tracker.Check(error);
}

namespace {

/// Colour models of one known object, one per camera, through the appearance store (cached under
/// models_dir). Errors name the object label; the store's message names the folder / file.
std::vector<ColorGmm> LoadKnownObjectModels(const Scene& scene, const SceneObject& object,
                                            const std::filesystem::path& models_dir,
                                            const AppearanceStoreOptions& store) {
  Scene one = scene;
  one.objects = {object};
  std::vector<std::vector<ColorGmm>> models;
  try {
    models = LearnOrLoadObjectModels(one, models_dir, store);
  } catch (const InputError& e) {
    throw InputError("multi-object stage: appearance data of object " + std::to_string(object.label) + " (" +
                     object.appearance_dir.string() + "): " + e.what());
  }
  if (models.size() != 1 || models[0].size() != scene.cameras.size())
    throw std::logic_error("multi-object stage: appearance store returned the wrong number of models");
  const bool any = std::any_of(models[0].begin(), models[0].end(), [](const ColorGmm& g) { return !g.Empty(); });
  if (!any)
    throw InputError("multi-object stage: object " + std::to_string(object.label) + " (" +
                     object.appearance_dir.string() +
                     "): no camera has enough object pixels for a colour model (check the *.mask.png files)");
  return std::move(models[0]);
}

void AddTiming(multiobject::MultiObjectTiming& sum, const multiobject::MultiObjectTiming& t) {
  sum.hull_s += t.hull_s;
  sum.likelihoods_s += t.likelihoods_s;
  sum.coarse_s += t.coarse_s;
  sum.buffers_s += t.buffers_s;
  sum.refined_s += t.refined_s;
  sum.discovery_s += t.discovery_s;
  sum.localization_s += t.localization_s;
  sum.total_s += t.total_s;
  sum.color_maps_s += t.color_maps_s;
  sum.splat_s += t.splat_s;
}

nlohmann::json TimingJson(const multiobject::MultiObjectTiming& t) {
  return {{"hull_s", t.hull_s},         {"likelihoods_s", t.likelihoods_s},
          {"coarse_s", t.coarse_s},     {"buffers_s", t.buffers_s},
          {"refined_s", t.refined_s},   {"discovery_s", t.discovery_s},
          {"localization_s", t.localization_s}, {"total_s", t.total_s},
          {"color_maps_s", t.color_maps_s},     {"splat_s", t.splat_s}};
}

}  // namespace

struct MultiObjectStage::Impl {
  MultiObjectStageOptions options;
  VolumeSpec volume;
  std::vector<int> known_labels;  // from Scene::objects
  std::unique_ptr<multiobject::MultiObjectTracker> tracker;
  int last_frame = std::numeric_limits<int>::min();
  int frames = 0;
  long inference_passes = 0;
  std::vector<std::pair<int, int>> discoveries;        // (label, frame)
  std::vector<std::pair<int, int>> reidentifications;  // (label, frame)
  std::vector<double> frame_seconds;
  multiobject::MultiObjectTiming timing;
  std::vector<int> labels;  // label ids known so far, ascending
};

MultiObjectStage::MultiObjectStage(const Scene& scene, const std::vector<Camera>& cameras,
                                   const VolumeSpec& volume, const MultiObjectStageOptions& options,
                                   const std::filesystem::path& models_dir)
    : impl_(std::make_unique<Impl>()) {
  CheckOptions(options, "multi-object options");
  if (cameras.empty()) throw InputError("multi-object stage: " + scene.scene_file.string() + ": no cameras");
  if (!scene.objects.empty() && cameras.size() != scene.cameras.size())
    throw std::invalid_argument("multi-object stage: " + std::to_string(cameras.size()) +
                                " cameras given for a scene with " + std::to_string(scene.cameras.size()));
  impl_->options = options;
  impl_->volume = volume;
  impl_->tracker = std::make_unique<multiobject::MultiObjectTracker>(cameras, volume, options.tracker);
  for (const SceneObject& object : scene.objects) {
    if (object.label <= 0)
      throw InputError("multi-object stage: " + scene.scene_file.string() + ": object label " +
                       std::to_string(object.label) + " (labels are >= 1)");
    if (std::find(impl_->known_labels.begin(), impl_->known_labels.end(), object.label) != impl_->known_labels.end())
      throw InputError("multi-object stage: " + scene.scene_file.string() + ": object label " +
                       std::to_string(object.label) + " listed twice");
    impl_->tracker->AddObject(object.label, LoadKnownObjectModels(scene, object, models_dir, options.store));
    impl_->known_labels.push_back(object.label);
  }
  impl_->labels = impl_->known_labels;
  std::sort(impl_->labels.begin(), impl_->labels.end());
}

MultiObjectStage::~MultiObjectStage() = default;

MultiObjectStageFrame MultiObjectStage::Process(int frame, double time_s, const std::vector<cv::Mat>& bgr,
                                                const std::vector<cv::Mat>& log_background,
                                                openvdb::FloatGrid::ConstPtr hull) {
  Impl& s = *impl_;
  if (frame <= s.last_frame)
    throw std::logic_error("MultiObjectStage::Process: frame " + std::to_string(frame) + " after frame " +
                           std::to_string(s.last_frame) + " (frames must come in increasing order)");
  if (hull) {
    const double hull_voxel_m = hull->transform().voxelSize()[0];
    if (std::abs(hull_voxel_m - s.volume.voxel_size_m) > 1e-6 * s.volume.voxel_size_m)
      throw std::invalid_argument("MultiObjectStage::Process: hull voxel size " + std::to_string(hull_voxel_m) +
                                  " m differs from the volume's " + std::to_string(s.volume.voxel_size_m) + " m");
  }
  multiobject::MultiObjectFrameInput in;
  in.frame = frame;
  in.time_s = time_s;
  in.bgr = bgr;
  in.log_background = log_background;
  in.hull = std::move(hull);
  const multiobject::MultiObjectFrameResult r = s.tracker->ProcessFrame(in);
  s.last_frame = frame;

  MultiObjectStageFrame out;
  out.frame = frame;
  out.time_s = time_s;
  out.tracks = r.tracks;
  out.new_labels = r.new_labels;
  out.reidentified_labels = r.reidentified_labels;
  out.timing = r.timing;

  // Output contract: p_object[k - 1] is label k's grid (WriteDynamicVdb names it p_object_<k>);
  // labels that are not in the tracker (a gap in the scene's numbering) get empty grids.
  const DynamicFrameGrids built =
      multiobject::BuildMultiObjectGrids(r, s.options.tracker.p_min_stored, s.options.label_threshold);
  const int max_label = r.label_ids.empty() ? 0 : *std::max_element(r.label_ids.begin(), r.label_ids.end());
  out.grids.frame = frame;
  out.grids.time_s = time_s;
  out.grids.p_object.resize(max_label);
  for (size_t k = 0; k < r.label_ids.size(); ++k) out.grids.p_object[r.label_ids[k] - 1] = built.p_object[k];
  const auto xform = openvdb::math::Transform::createLinearTransform(s.volume.voxel_size_m);
  for (int k = 0; k < max_label; ++k)
    if (!out.grids.p_object[k]) {
      out.grids.p_object[k] = openvdb::FloatGrid::create(0.f);
      out.grids.p_object[k]->setTransform(xform->copy());
      out.grids.p_object[k]->setName("p_object_" + std::to_string(k + 1));
    }
  out.grids.p_unknown = built.p_unknown;
  out.grids.label = built.label;
  for (auto* grid : {&out.grids.p_unknown, &out.grids.label}) {
    (*grid)->insertMeta("frame", openvdb::Int32Metadata(frame));
    (*grid)->insertMeta("time_s", openvdb::FloatMetadata(static_cast<float>(time_s)));
  }
  for (auto& grid : out.grids.p_object) {
    grid->insertMeta("frame", openvdb::Int32Metadata(frame));
    grid->insertMeta("time_s", openvdb::FloatMetadata(static_cast<float>(time_s)));
  }

  // Summary state.
  ++s.frames;
  s.inference_passes += r.inference_passes;
  for (int l : r.new_labels) s.discoveries.emplace_back(l, frame);
  for (int l : r.reidentified_labels) s.reidentifications.emplace_back(l, frame);
  s.labels = r.label_ids;
  std::sort(s.labels.begin(), s.labels.end());
  s.frame_seconds.push_back(r.timing.total_s);
  AddTiming(s.timing, r.timing);
  return out;
}

void MultiObjectStage::SetOccluderUpdateHook(std::function<void(const multiobject::OccluderUpdateContext&)> hook) {
  impl_->tracker->SetOccluderUpdateHook(std::move(hook));
}

void MultiObjectStage::SaveState(const std::filesystem::path& dir) const {
  const Impl& s = *impl_;
  impl_->tracker->SaveState(dir / "tracker");
  nlohmann::json pairs_d = nlohmann::json::array(), pairs_r = nlohmann::json::array();
  for (const auto& [label, frame] : s.discoveries) pairs_d.push_back({label, frame});
  for (const auto& [label, frame] : s.reidentifications) pairs_r.push_back({label, frame});
  const nlohmann::json j = {{"format", "obscura-multi-object-stage"}, {"version", 1},
                            {"last_frame", s.last_frame},          {"frames", s.frames},
                            {"inference_passes", s.inference_passes}, {"labels", s.labels},
                            {"discoveries", pairs_d},              {"reidentifications", pairs_r}};
  WriteTextFileAtomically(dir / "stage.json", j.dump(2) + "\n");
}

void MultiObjectStage::LoadState(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "stage.json";
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open (no multi-object state)");
  Impl& s = *impl_;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("format") != "obscura-multi-object-stage" || j.at("version") != 1)
      throw InputError(file.string() + ": not a multi-object stage state of version 1");
    impl_->tracker->LoadState(dir / "tracker");
    s.last_frame = j.at("last_frame").get<int>();
    s.frames = j.at("frames").get<int>();
    s.inference_passes = j.at("inference_passes").get<long>();
    s.labels = j.at("labels").get<std::vector<int>>();
    s.discoveries.clear();
    s.reidentifications.clear();
    for (const auto& p : j.at("discoveries")) s.discoveries.emplace_back(p.at(0).get<int>(), p.at(1).get<int>());
    for (const auto& p : j.at("reidentifications"))
      s.reidentifications.emplace_back(p.at(0).get<int>(), p.at(1).get<int>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": malformed multi-object stage state (" + e.what() + ")");
  }
}

std::vector<int> MultiObjectStage::Labels() const { return impl_->labels; }

nlohmann::json MultiObjectStage::SummaryJson() const {
  const Impl& s = *impl_;
  nlohmann::json discoveries = nlohmann::json::array(), reids = nlohmann::json::array();
  for (const auto& [label, frame] : s.discoveries) discoveries.push_back({{"label", label}, {"frame", frame}});
  for (const auto& [label, frame] : s.reidentifications) reids.push_back({{"label", label}, {"frame", frame}});
  double median_s = 0;
  if (!s.frame_seconds.empty()) {
    std::vector<double> v = s.frame_seconds;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    median_s = v[v.size() / 2];
    if (v.size() % 2 == 0) {
      const double lower = *std::max_element(v.begin(), v.begin() + v.size() / 2);
      median_s = 0.5 * (median_s + lower);
    }
  }
  return {{"enabled", true},
          {"frames", s.frames},
          {"labels", s.labels},
          {"known_labels", s.known_labels},
          {"discoveries", discoveries},
          {"reidentifications", reids},
          {"inference_passes", s.inference_passes},
          {"per_frame_median_s", median_s},
          {"timing", TimingJson(s.timing)}};
}

}  // namespace obscura
