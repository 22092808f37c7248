// SPDX-License-Identifier: Apache-2.0
/// @file evaluate.cc
/// @brief The evaluator: per-frame counting (parallel over frames), sequence-level matching,
///        tracking and occluder scores, and the text / JSON / CSV reports.
#include "obscura/eval/evaluate.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "obscura/core/error.h"
#include "obscura/core/options_error.h"
#include "obscura/core/progress.h"
#include "obscura/eval/discovery_score.h"
#include "obscura/eval/frame_counts.h"
#include "obscura/eval/label_matching.h"
#include "obscura/eval/lattice.h"
#include "obscura/eval/occluded_recall.h"
#include "obscura/eval/revealed_occluder.h"
#include "obscura/eval/tracks_csv.h"
#include "obscura/eval/truth_positions.h"

namespace obscura::eval {
namespace fs = std::filesystem;

bool EvalOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(ghost_distance_m >= 0) || !std::isfinite(ghost_distance_m)) return fail("ghost_distance_m must be >= 0");
  if (!(occluder.p_occluder >= 0 && occluder.p_occluder < 1)) return fail("occluder.p_occluder must be in [0, 1)");
  if (!(occluder.reliability >= 0 && occluder.reliability < 1)) return fail("occluder.reliability must be in [0, 1)");
  if (frames && (frames->first < 0 || frames->last < frames->first)) return fail("frames must satisfy 0 <= first <= last");
  return true;
}

namespace {

std::string FrameName(int frame) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d", frame);
  return name;
}

std::optional<double> Ratio(double num, double den) {
  if (den <= 0) return std::nullopt;
  return num / den;
}

/// Counts of one frame plus what the evaluator needs beside them.
struct FrameData {
  FrameCounts counts;
  double truth_voxel_size_m = 0;
  double result_voxel_size_m = 0;
  std::int64_t outside_volume = 0;
  OccludedRecallCounts occluded;
};

/// gt/silhouettes or gt/masks image of camera `camera` at `frame`: 8UC1 of the camera's size.
cv::Mat ReadGtLabelImage(const fs::path& file, const Camera& camera, int frame) {
  const cv::Mat image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (image.empty())
    throw InputError(file.string() + ": unreadable (camera " + camera.name + ", frame " + std::to_string(frame) + ")");
  if (image.type() != CV_8UC1 || image.cols != camera.image_width || image.rows != camera.image_height)
    throw InputError(file.string() + ": expected an 8-bit single-channel " + std::to_string(camera.image_width) + "x" +
                     std::to_string(camera.image_height) + " image (camera " + camera.name + ", frame " +
                     std::to_string(frame) + ")");
  return image;
}

/// Overlap matrix among predicted labels >= 1 and true labels >= 1 of `counts` (one frame or the
/// sum of all), with the label lists (sorted) that index its rows and columns.
struct OverlapTable {
  std::vector<int> predicted, truth;
  std::vector<std::vector<std::int64_t>> overlap;
};

OverlapTable MakeTable(const std::map<std::pair<int, int>, std::int64_t>& overlap, const std::set<int>& predicted,
                       const std::set<int>& truth) {
  OverlapTable table;
  table.predicted.assign(predicted.begin(), predicted.end());
  table.truth.assign(truth.begin(), truth.end());
  std::map<int, int> row, col;
  for (size_t i = 0; i < table.predicted.size(); ++i) row[table.predicted[i]] = static_cast<int>(i);
  for (size_t j = 0; j < table.truth.size(); ++j) col[table.truth[j]] = static_cast<int>(j);
  table.overlap.assign(table.predicted.size(), std::vector<std::int64_t>(table.truth.size(), 0));
  for (const auto& [pair, count] : overlap) {
    const auto r = row.find(pair.first), c = col.find(pair.second);
    if (r != row.end() && c != col.end()) table.overlap[r->second][c->second] += count;
  }
  return table;
}

std::map<int, int> MatchTable(const OverlapTable& table) {
  std::map<int, int> truth_of_predicted;
  const LabelAssignment a = MaxOverlapAssignment(table.overlap);
  for (size_t r = 0; r < a.column_of_row.size(); ++r)
    if (a.column_of_row[r] >= 0) truth_of_predicted[table.predicted[r]] = table.truth[a.column_of_row[r]];
  return truth_of_predicted;
}

}  // namespace

EvalSummary EvaluateResult(const fs::path& dataset, const fs::path& result_dir, const EvalOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  CheckOptions(options, "eval options");
  const fs::path scene_file = fs::is_directory(dataset) ? dataset / "scene.yaml" : dataset;
  SceneLoadOptions load;
  load.check_images = false;
  const Scene scene = LoadScene(scene_file, load);
  const fs::path gt_dir = scene.root_dir / "gt";
  if (!fs::is_directory(result_dir)) throw InputError(result_dir.string() + ": result folder not found");

  EvalSummary summary;
  summary.dataset = scene.scene_file.string();
  summary.result_dir = result_dir.string();
  summary.frames = options.frames.value_or(scene.frame_range);

  // Check every needed file up front, so that a missing one fails before any work.
  std::vector<int> frames;
  for (int f = summary.frames.first; f <= summary.frames.last; ++f) frames.push_back(f);
  for (int f : frames) {
    for (const fs::path& p : {gt_dir / "occupancy" / (FrameName(f) + ".vdb"), result_dir / "frames" / FrameName(f) / "dynamic.vdb"})
      if (!fs::is_regular_file(p)) throw InputError(p.string() + ": file not found (frame " + std::to_string(f) + ")");
  }
  // Occluded recall (occluded_recall.h) needs both true silhouettes and visible masks of every frame.
  auto gt_image = [&](const char* kind, size_t camera, int f) {
    return gt_dir / kind / scene.cameras[camera].name / (FrameName(f) + ".png");
  };
  bool score_occluded = options.score_occluded && fs::is_directory(gt_dir / "silhouettes") && fs::is_directory(gt_dir / "masks");
  for (int f : frames)
    for (size_t c = 0; c < scene.cameras.size() && score_occluded; ++c)
      for (const char* kind : {"silhouettes", "masks"})
        if (!fs::is_regular_file(gt_image(kind, c, f)))
          throw InputError(gt_image(kind, c, f).string() + ": file not found (camera " + scene.cameras[c].name +
                           ", frame " + std::to_string(f) + "; or score without --no-occluded)");
  const fs::path gt_occluder_file = gt_dir / "occluder.vdb";
  const fs::path occluder_file = result_dir / "occluder" / "occluder.vdb";
  if (options.score_occluder)
    for (const fs::path& p : {gt_occluder_file, occluder_file})
      if (!fs::is_regular_file(p)) throw InputError(p.string() + ": file not found (or score without --no-occluder)");

  // Per frame: read, sample the prediction on the gt lattice, count.
  std::vector<FrameData> data(frames.size());
  auto objects_union = openvdb::BoolGrid::create(false);
  std::mutex union_mutex;
  ProgressBar progress("eval", static_cast<long>(frames.size()));
  auto process = [&](size_t i) {
    const int f = frames[i];
    const fs::path truth_file = gt_dir / "occupancy" / (FrameName(f) + ".vdb");
    const fs::path result_file = result_dir / "frames" / FrameName(f) / "dynamic.vdb";
    const openvdb::FloatGrid::Ptr truth = ReadFloatGrid(truth_file, "label");
    const openvdb::FloatGrid::Ptr predicted = ReadFloatGrid(result_file, "label");
    FrameData& d = data[i];
    d.truth_voxel_size_m = LatticeVoxelSize(*truth, truth_file.string());
    d.result_voxel_size_m = LatticeVoxelSize(*predicted, result_file.string());
    const openvdb::CoordBBox box = VolumeIndexBox(scene.volume, d.truth_voxel_size_m);
    d.outside_volume = CountActiveOutside(*predicted, VolumeIndexBox(scene.volume, d.result_voxel_size_m));
    openvdb::FloatGrid::Ptr sampled = predicted;
    if (!SameVoxelSize(d.truth_voxel_size_m, d.result_voxel_size_m))
      sampled = ResampleNearest(*predicted, d.truth_voxel_size_m, box);
    d.counts = CountFrame(*truth, *sampled, box, d.truth_voxel_size_m, options.ghost_distance_m);
    d.counts.frame = f;
    if (score_occluded) {
      std::vector<cv::Mat> silhouettes, visible;
      for (size_t c = 0; c < scene.cameras.size(); ++c) {
        silhouettes.push_back(ReadGtLabelImage(gt_image("silhouettes", c, f), scene.cameras[c], f));
        visible.push_back(ReadGtLabelImage(gt_image("masks", c, f), scene.cameras[c], f));
      }
      d.occluded = CountOccludedRecall(*truth, *sampled, box, d.truth_voxel_size_m, scene.cameras, silhouettes, visible);
    }
    if (options.score_occluder) {
      const openvdb::BoolGrid::Ptr mask = TrueForegroundMask(*truth, box);
      std::lock_guard<std::mutex> lock(union_mutex);
      if (objects_union->empty()) objects_union->setTransform(mask->transform().copy());
      objects_union->tree().topologyUnion(mask->tree());
    }
    progress.Tick();
  };
  if (options.threaded) tbb::parallel_for(size_t(0), frames.size(), process);
  else for (size_t i = 0; i < frames.size(); ++i) process(i);
  progress.Finish();

  // One lattice for the whole sequence.
  const double h = data.empty() ? scene.volume.voxel_size_m : data[0].truth_voxel_size_m;
  for (size_t i = 0; i < data.size(); ++i) {
    if (!SameVoxelSize(data[i].truth_voxel_size_m, h))
      throw InputError((gt_dir / "occupancy" / (FrameName(frames[i]) + ".vdb")).string() + ": voxel size " +
                       std::to_string(data[i].truth_voxel_size_m) + " m differs from frame " +
                       std::to_string(frames[0]) + "'s " + std::to_string(h) + " m");
    if (!SameVoxelSize(data[i].result_voxel_size_m, data[0].result_voxel_size_m))
      throw InputError((result_dir / "frames" / FrameName(frames[i]) / "dynamic.vdb").string() +
                       ": voxel size differs from the first frame's");
    summary.predicted_voxels_outside_volume += data[i].outside_volume;
    if (score_occluded) {
      if (!summary.occluded) summary.occluded.emplace();
      *summary.occluded += data[i].occluded;
    }
  }
  summary.truth_voxel_size_m = h;
  summary.result_voxel_size_m = data.empty() ? h : data[0].result_voxel_size_m;
  summary.resampled = !SameVoxelSize(summary.truth_voxel_size_m, summary.result_voxel_size_m);
  const double voxel_m3 = h * h * h;
  if (summary.predicted_voxels_outside_volume > 0)
    summary.warnings.push_back(std::to_string(summary.predicted_voxels_outside_volume) +
                               " predicted foreground voxels lie outside the scene volume (not scored)");

  // Sequence-level matching of predicted labels (>= 1) to true labels.
  std::set<int> predicted_labels, true_labels;
  std::map<std::pair<int, int>, std::int64_t> total_overlap;
  for (const FrameData& d : data) {
    for (const auto& [p, n] : d.counts.predicted_voxels)
      if (p >= 1) predicted_labels.insert(p);
    for (const auto& [t, n] : d.counts.true_voxels) true_labels.insert(t);
    for (const auto& [pair, n] : d.counts.overlap) total_overlap[pair] += n;
  }
  const std::map<int, int> truth_of_predicted = MatchTable(MakeTable(total_overlap, predicted_labels, true_labels));
  std::map<int, int> predicted_of_truth;
  for (const auto& [p, t] : truth_of_predicted) predicted_of_truth[t] = p;
  for (int p : predicted_labels)
    if (!truth_of_predicted.count(p)) summary.unmatched_predicted_labels.push_back(p);

  // Per-frame matchings for identity switches.
  std::vector<std::vector<LabelPair>> frame_matches(data.size());
  for (size_t i = 0; i < data.size(); ++i) {
    std::set<int> p_set, t_set;
    for (const auto& [p, n] : data[i].counts.predicted_voxels)
      if (p >= 1) p_set.insert(p);
    for (const auto& [t, n] : data[i].counts.true_voxels) t_set.insert(t);
    for (const auto& [p, t] : MatchTable(MakeTable(data[i].counts.overlap, p_set, t_set)))
      frame_matches[i].push_back({p, t});
  }
  const IdSwitchCount switches = CountIdSwitches(frame_matches);
  summary.id_switches = switches.total;

  // Frame scores and pooled sums.
  std::int64_t sum_inter = 0, sum_union = 0, sum_predicted = 0, sum_correct = 0, sum_on_objects = 0;
  double sum_ghost_m3 = 0;
  std::map<int, ObjectScore> objects;
  for (int t : true_labels) {
    objects[t].truth_label = t;
    const auto m = predicted_of_truth.find(t);
    if (m != predicted_of_truth.end()) objects[t].predicted_label = m->second;
  }
  for (size_t i = 0; i < data.size(); ++i) {
    const FrameCounts& c = data[i].counts;
    FrameScore fs_row;
    fs_row.frame = c.frame;
    const std::int64_t inter = c.ForegroundIntersection(), pred = c.PredictedForeground(), truth = c.TrueForeground();
    const std::int64_t uni = pred + truth - inter;
    fs_row.foreground_iou = Ratio(inter, uni);
    sum_inter += inter;
    sum_union += uni;
    std::int64_t correct = 0;
    for (const auto& [pair, n] : c.overlap) {
      if (pair.second > 0) sum_on_objects += n;
      const auto m = truth_of_predicted.find(pair.first);
      if (m != truth_of_predicted.end() && m->second == pair.second) correct += n;
    }
    fs_row.label_precision = Ratio(correct, pred);
    sum_predicted += pred;
    sum_correct += correct;
    fs_row.true_m3 = truth * voxel_m3;
    fs_row.predicted_m3 = pred * voxel_m3;
    const auto u = c.predicted_voxels.find(-1);
    fs_row.unknown_m3 = (u == c.predicted_voxels.end() ? 0 : u->second) * voxel_m3;
    fs_row.ghost_m3 = c.ghost_voxels * voxel_m3;
    sum_ghost_m3 += fs_row.ghost_m3;
    fs_row.id_switches = switches.per_frame[i];
    for (auto& [t, obj] : objects) {
      const auto tv = c.true_voxels.find(t);
      const std::int64_t t_n = tv == c.true_voxels.end() ? 0 : tv->second;
      std::int64_t p_n = 0, o_n = 0;
      if (obj.predicted_label) {
        const auto pv = c.predicted_voxels.find(*obj.predicted_label);
        p_n = pv == c.predicted_voxels.end() ? 0 : pv->second;
        const auto ov = c.overlap.find({*obj.predicted_label, t});
        o_n = ov == c.overlap.end() ? 0 : ov->second;
      }
      obj.true_voxels += t_n;
      obj.predicted_voxels += p_n;
      obj.intersection_voxels += o_n;
      if (t_n + p_n > 0) fs_row.object_iou[t] = static_cast<double>(o_n) / (t_n + p_n - o_n);
    }
    summary.per_frame.push_back(fs_row);
  }
  summary.foreground_iou = Ratio(sum_inter, sum_union);
  summary.label_precision = Ratio(sum_correct, sum_predicted);
  summary.label_accuracy_on_objects = Ratio(sum_correct, sum_on_objects);
  summary.ghost_m3_per_frame = data.empty() ? 0 : sum_ghost_m3 / data.size();
  double iou_sum = 0;
  for (auto& [t, obj] : objects) {
    if (!obj.predicted_label) continue;
    obj.iou = Ratio(obj.intersection_voxels, obj.true_voxels + obj.predicted_voxels - obj.intersection_voxels);
    iou_sum += obj.iou.value_or(0);
    ++summary.objects_matched;
  }
  summary.objects_true = static_cast<int>(objects.size());
  if (summary.objects_matched > 0) summary.object_iou = iou_sum / summary.objects_matched;

  // Tracking error on the ground plane.
  const fs::path tracks_file = result_dir / "tracks.csv";
  if (fs::is_regular_file(tracks_file)) {
    const std::vector<TrackRow> rows = ReadTracksCsv(tracks_file);
    TruthPositions truth;
    const fs::path objects_json = gt_dir / "objects.json";
    if (fs::is_regular_file(objects_json)) truth = ReadObjectsJson(objects_json);
    if (truth.by_frame.empty()) {
      if (fs::is_regular_file(objects_json))
        summary.warnings.push_back(objects_json.string() + ": no per-frame positions found; using voxel centroids");
      truth.source = "occupancy_centroid";
      for (const FrameData& d : data)
        for (const auto& [t, n] : d.counts.true_voxels) {
          const openvdb::Vec3d sum = d.counts.true_index_sum.at(t);
          truth.by_frame[d.counts.frame][t] = Eigen::Vector2d(sum.x() / n * h, sum.y() / n * h);
        }
    }
    summary.track_truth = truth.source;
    std::map<int, size_t> row_of_frame;
    for (size_t i = 0; i < frames.size(); ++i) row_of_frame[frames[i]] = i;
    double err_sum = 0;
    std::map<int, double> err_by_object;
    for (const TrackRow& row : rows) {
      if (row.state == "lost") continue;
      const auto fr = row_of_frame.find(row.frame);
      const auto m = truth_of_predicted.find(row.label);
      if (fr == row_of_frame.end() || m == truth_of_predicted.end() || !truth.Has(row.frame, m->second)) continue;
      const Eigen::Vector2d xy = truth.by_frame.at(row.frame).at(m->second);
      const double err_mm = 1000.0 * std::hypot(row.x_m - xy.x(), row.y_m - xy.y());
      summary.per_frame[fr->second].track_error_mm[m->second] = err_mm;
      err_sum += err_mm;
      ++summary.track_samples;
      err_by_object[m->second] += err_mm;
      ++objects[m->second].track_samples;
    }
    if (summary.track_samples > 0) summary.track_error_mm = err_sum / summary.track_samples;
    for (auto& [t, obj] : objects)
      if (obj.track_samples > 0) obj.track_error_mm = err_by_object[t] / obj.track_samples;

    // Discovery (a multi-object run: it wrote tracks.csv). Presence from the gt voxels; "wholly
    // inside" from objects.json where it says so.
    PresenceByFrame presence;
    std::vector<std::set<int>> present_labels(data.size());
    for (size_t i = 0; i < data.size(); ++i) {
      const int frame = data[i].counts.frame;
      const auto wholly = truth.wholly_inside.find(frame);
      for (const auto& [t, n] : data[i].counts.true_voxels) {
        if (n <= 0) continue;
        bool inside = true;
        if (wholly != truth.wholly_inside.end()) {
          const auto w = wholly->second.find(t);
          if (w != wholly->second.end()) inside = w->second;
        }
        presence[frame][t] = {true, inside};
      }
      for (const auto& [p, n] : data[i].counts.predicted_voxels)
        if (p >= 1 && n > 0) present_labels[i].insert(p);
    }
    summary.discovery = ScoreDiscovery(frames, frame_matches, present_labels, presence);
  }
  for (auto& [t, obj] : objects) summary.objects.push_back(obj);

  // Occluder.
  if (options.score_occluder) {
    const openvdb::FloatGrid::Ptr truth_occluder = ReadFloatGrid(gt_occluder_file, "occluder");
    const double h_o = LatticeVoxelSize(*truth_occluder, gt_occluder_file.string());
    auto truth_mask = openvdb::BoolGrid::create(false);
    truth_mask->setTransform(openvdb::math::Transform::createLinearTransform(h_o));
    {
      auto acc = truth_mask->getAccessor();
      ForEachActiveVoxel(*truth_occluder, VolumeIndexBox(scene.volume, h_o), [&](const openvdb::Coord& ijk, float v) {
        if (v > 0.5f) acc.setValueOn(ijk, true);
      });
    }
    if (objects_union->empty()) objects_union->setTransform(openvdb::math::Transform::createLinearTransform(h));
    const openvdb::BoolGrid::Ptr revealed =
        ComputeRevealedOccluder(*truth_mask, h_o, *objects_union, scene.cameras, options.threaded);
    const openvdb::FloatGrid::Ptr p_occluder = ReadFloatGrid(occluder_file, "p_occluder");
    const openvdb::FloatGrid::Ptr reliability = ReadFloatGrid(occluder_file, "reliability");
    summary.occluder = ScoreOccluder(*p_occluder, *reliability, *truth_mask, *revealed, h_o, scene.volume, options.occluder);
    summary.occluder_concavity = ScoreOccluderConcavities(*p_occluder, *reliability, *truth_mask, h_o, *objects_union,
                                                          scene.cameras, scene.volume, options.occluder,
                                                          options.threaded);
    for (const std::string& w : summary.occluder->warnings) summary.warnings.push_back(w);
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

// ---------------------------------------------------------------------------------------------
// Reports.

namespace {

nlohmann::json OptionalJson(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
nlohmann::json OptionalJson(const std::optional<int>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json DiscoveryJson(const DiscoveryScore& d) {
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectDiscovery& o : d.objects) {
    nlohmann::json episodes = nlohmann::json::array();
    for (const EntryEpisode& e : o.episodes)
      episodes.push_back({{"first_frame", e.first_frame},
                          {"last_frame", e.last_frame},
                          {"entered_frame", OptionalJson(e.entered_frame)},
                          {"labelled_frame", OptionalJson(e.labelled_frame)},
                          {"latency_frames", OptionalJson(e.latency_frames)},
                          {"labels", e.labels}});
    objects.push_back({{"truth_label", o.truth_label},
                       {"episodes", episodes},
                       {"keeps_label", o.keeps_label ? nlohmann::json(*o.keeps_label) : nlohmann::json(nullptr)}});
  }
  nlohmann::json spurious = nlohmann::json::array();
  for (const SpuriousLabel& l : d.spurious)
    spurious.push_back({{"label", l.label},
                        {"frames_spurious", l.frames_spurious},
                        {"longest_run_frames", l.longest_run_frames},
                        {"longest_run_first_frame", l.longest_run_first_frame}});
  return {{"max_latency_frames", OptionalJson(d.max_latency_frames)},
          {"episodes_entered", d.episodes_entered},
          {"episodes_never_labelled", d.episodes_never_labelled},
          {"episodes_with_several_labels", d.episodes_with_several_labels},
          {"objects_losing_label", d.objects_losing_label},
          {"max_spurious_run_frames", d.max_spurious_run_frames},
          {"objects", objects},
          {"spurious_labels", spurious}};
}

std::string DiscoveryText(const DiscoveryScore& d) {
  std::ostringstream out;
  out << "  discovery           max latency " << (d.max_latency_frames ? std::to_string(*d.max_latency_frames) : "n/a")
      << " frames, " << d.episodes_entered << " entries (" << d.episodes_never_labelled << " never labelled, "
      << d.episodes_with_several_labels << " with several labels), " << d.objects_losing_label
      << " objects lose their label on re-entry, longest spurious label " << d.max_spurious_run_frames << " frames\n";
  for (const ObjectDiscovery& o : d.objects) {
    out << "    object " << o.truth_label << ":";
    for (const EntryEpisode& e : o.episodes) {
      out << " [" << e.first_frame << ".." << e.last_frame << " entered "
          << (e.entered_frame ? std::to_string(*e.entered_frame) : "-") << " labelled "
          << (e.labelled_frame ? std::to_string(*e.labelled_frame) : "-") << " labels";
      if (e.labels.empty()) out << " none";
      for (int l : e.labels) out << " " << l;
      out << "]";
    }
    if (o.keeps_label) out << (*o.keeps_label ? "  keeps its label" : "  LOSES its label");
    out << "\n";
  }
  for (const SpuriousLabel& l : d.spurious)
    out << "    spurious label " << l.label << ": " << l.frames_spurious << " frames, longest run "
        << l.longest_run_frames << " from frame " << l.longest_run_first_frame << "\n";
  return out.str();
}

nlohmann::json OccluderSetJson(const OccluderSetScore& s) {
  return {{"predicted_voxels", s.predicted_voxels}, {"predicted_m3", s.predicted_m3},
          {"precision", OptionalJson(s.precision)},  {"recall", OptionalJson(s.recall)},
          {"recall_all", OptionalJson(s.recall_all)}};
}

nlohmann::json ConcavityCountsJson(const ConcavityCounts& c) {
  return {{"concavity_voxels", c.concavity_voxels},
          {"revealed_voxels", c.revealed_voxels},
          {"scored_voxels", c.scored_voxels},
          {"raw_occluder_fraction", OptionalJson(c.raw_occluder_fraction)},
          {"reliable_occluder_fraction", OptionalJson(c.reliable_occluder_fraction)},
          {"observed_free_fraction", OptionalJson(c.observed_free_fraction)}};
}

nlohmann::json ConcavityJson(const ConcavityScore& s) {
  nlohmann::json j = ConcavityCountsJson(s.total);
  j["truth_voxel_size_m"] = s.truth_voxel_size_m;
  j["revealed_m3"] = s.revealed_m3;
  nlohmann::json components = nlohmann::json::array();
  for (const ConcavityComponent& c : s.components) {
    nlohmann::json cj = ConcavityCountsJson(c.counts);
    cj["min_world_m"] = {c.min_world_m.x(), c.min_world_m.y(), c.min_world_m.z()};
    cj["max_world_m"] = {c.max_world_m.x(), c.max_world_m.y(), c.max_world_m.z()};
    cj["occluder_voxels"] = c.occluder_voxels;
    components.push_back(cj);
  }
  j["components"] = components;
  return j;
}

std::string Fixed(const std::optional<double>& v, int digits) {
  if (!v) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, *v);
  return buf;
}

}  // namespace

nlohmann::json ToJson(const EvalSummary& s) {
  nlohmann::json j;
  j["dataset"] = s.dataset;
  j["result"] = s.result_dir;
  j["frames"] = {s.frames.first, s.frames.last};
  j["truth_voxel_size_m"] = s.truth_voxel_size_m;
  j["result_voxel_size_m"] = s.result_voxel_size_m;
  j["resampled"] = s.resampled;
  j["foreground_iou"] = OptionalJson(s.foreground_iou);
  j["object_iou"] = OptionalJson(s.object_iou);
  j["label_precision"] = OptionalJson(s.label_precision);
  j["label_accuracy_on_objects"] = OptionalJson(s.label_accuracy_on_objects);
  j["ghost_m3_per_frame"] = s.ghost_m3_per_frame;
  j["track_error_mm"] = OptionalJson(s.track_error_mm);
  j["track_samples"] = s.track_samples;
  j["track_truth"] = s.track_truth;
  j["id_switches"] = s.id_switches;
  j["objects_true"] = s.objects_true;
  j["objects_matched"] = s.objects_matched;
  j["predicted_voxels_outside_volume"] = s.predicted_voxels_outside_volume;
  // Recall on true voxels that a static occluder hides from >= 1 / >= 2 views (occluded_recall.h).
  j["occluded_recall"] = s.occluded ? OptionalJson(s.occluded->Recall1()) : nlohmann::json(nullptr);
  j["occluded_recall_2"] = s.occluded ? OptionalJson(s.occluded->Recall2()) : nlohmann::json(nullptr);
  j["occluded_voxels"] = s.occluded ? nlohmann::json(s.occluded->hidden_1) : nlohmann::json(nullptr);
  j["occluded_voxels_2"] = s.occluded ? nlohmann::json(s.occluded->hidden_2) : nlohmann::json(nullptr);
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectScore& o : s.objects)
    objects.push_back({{"truth_label", o.truth_label},
                       {"predicted_label", o.predicted_label ? nlohmann::json(*o.predicted_label) : nlohmann::json(nullptr)},
                       {"iou", OptionalJson(o.iou)},
                       {"true_voxels", o.true_voxels},
                       {"predicted_voxels", o.predicted_voxels},
                       {"intersection_voxels", o.intersection_voxels},
                       {"track_error_mm", OptionalJson(o.track_error_mm)},
                       {"track_samples", o.track_samples}});
  j["objects"] = objects;
  j["unmatched_predicted_labels"] = s.unmatched_predicted_labels;
  if (s.occluder) {
    const OccluderScore& o = *s.occluder;
    j["occluder"] = {{"map_voxel_size_m", o.map_voxel_size_m}, {"truth_voxel_size_m", o.truth_voxel_size_m},
                     {"truth_voxels", o.truth_voxels},         {"revealed_voxels", o.revealed_voxels},
                     {"truth_m3", o.truth_m3},                 {"revealed_m3", o.revealed_m3},
                     {"raw", OccluderSetJson(o.raw)},          {"reliable", OccluderSetJson(o.reliable)}};
    if (s.occluder_concavity) j["occluder"]["concavity"] = ConcavityJson(*s.occluder_concavity);
  } else {
    j["occluder"] = nullptr;
  }
  j["discovery"] = s.discovery ? DiscoveryJson(*s.discovery) : nlohmann::json(nullptr);
  j["warnings"] = s.warnings;
  j["seconds"] = s.seconds;
  return j;
}

std::string ToText(const EvalSummary& s) {
  std::ostringstream out;
  out << "eval " << s.result_dir << "\n  against " << s.dataset << " gt, frames " << s.frames.first << ".."
      << s.frames.last << ", gt voxel " << s.truth_voxel_size_m << " m, result voxel " << s.result_voxel_size_m << " m"
      << (s.resampled ? " (sampled at gt voxel centres)" : "") << "\n";
  out << "  foreground_iou      " << Fixed(s.foreground_iou, 4) << "\n";
  out << "  object_iou          " << Fixed(s.object_iou, 4) << "  (" << s.objects_matched << " of " << s.objects_true
      << " true objects matched)\n";
  out << "  label_precision     " << Fixed(s.label_precision, 4) << "  (on true objects: "
      << Fixed(s.label_accuracy_on_objects, 4) << ")\n";
  out << "  ghost_m3_per_frame  " << Fixed(s.ghost_m3_per_frame, 5) << "\n";
  out << "  track_error_mm      " << Fixed(s.track_error_mm, 1);
  if (s.track_truth.empty()) out << "  (no tracks.csv)\n";
  else out << "  (" << s.track_samples << " samples, truth: " << s.track_truth << ")\n";
  out << "  id_switches         " << s.id_switches << "\n";
  if (s.occluded)
    out << "  occluded_recall     " << Fixed(s.occluded->Recall1(), 4) << "  (" << s.occluded->hidden_1
        << " true voxels hidden from >= 1 view by a static occluder), occluded_recall_2 "
        << Fixed(s.occluded->Recall2(), 4) << " (" << s.occluded->hidden_2 << " from >= 2)\n";
  else
    out << "  occluded_recall     not scored (no gt/silhouettes and gt/masks)\n";
  if (s.discovery) out << DiscoveryText(*s.discovery);
  for (const ObjectScore& o : s.objects) {
    out << "  object " << o.truth_label << " <- ";
    if (o.predicted_label) out << "label " << *o.predicted_label;
    else out << "unmatched";
    out << "  iou " << Fixed(o.iou, 4) << "  track " << Fixed(o.track_error_mm, 1) << " mm\n";
  }
  if (!s.unmatched_predicted_labels.empty()) {
    out << "  unmatched predicted labels:";
    for (int p : s.unmatched_predicted_labels) out << " " << p;
    out << "\n";
  }
  if (s.occluder) {
    const OccluderScore& o = *s.occluder;
    out << "  occluder (map voxel " << o.map_voxel_size_m << " m): true " << Fixed(o.truth_m3, 4) << " m3, revealed "
        << Fixed(o.revealed_m3, 4) << " m3\n";
    for (const auto& [name, set] : {std::pair<const char*, const OccluderSetScore*>{"raw     ", &o.raw},
                                    std::pair<const char*, const OccluderSetScore*>{"reliable", &o.reliable}})
      out << "    " << name << "  precision " << Fixed(set->precision, 4) << "  recall " << Fixed(set->recall, 4)
          << "  recall_all " << Fixed(set->recall_all, 4) << "  (" << Fixed(set->predicted_m3, 4) << " m3)\n";
    if (s.occluder_concavity) {
      const ConcavityScore& c = *s.occluder_concavity;
      auto counts = [&](const ConcavityCounts& n) {
        std::ostringstream line;
        line << "called occluder: raw " << Fixed(n.raw_occluder_fraction, 3) << ", reliable "
             << Fixed(n.reliable_occluder_fraction, 3) << "; observed free " << Fixed(n.observed_free_fraction, 3)
             << "  (" << n.scored_voxels << " voxels)";
        return line.str();
      };
      out << "    concavities (revealed free space inside the true occluders' boxes, " << Fixed(c.revealed_m3, 4)
          << " m3): " << counts(c.total) << "\n";
      for (size_t k = 0; k < c.components.size(); ++k) {
        const ConcavityComponent& comp = c.components[k];
        if (comp.counts.scored_voxels == 0) continue;
        out << "      occluder " << k + 1 << " [" << Fixed(comp.min_world_m.x(), 2) << ".." << Fixed(comp.max_world_m.x(), 2)
            << ", " << Fixed(comp.min_world_m.y(), 2) << ".." << Fixed(comp.max_world_m.y(), 2) << ", "
            << Fixed(comp.min_world_m.z(), 2) << ".." << Fixed(comp.max_world_m.z(), 2) << "] m: " << counts(comp.counts)
            << "\n";
      }
    }
  } else {
    out << "  occluder            not scored\n";
  }
  for (const std::string& w : s.warnings) out << "  warning: " << w << "\n";
  return out.str();
}

std::string PerFrameCsv(const EvalSummary& s) {
  std::ostringstream out;
  out << "frame,foreground_iou,label_precision,true_m3,predicted_m3,unknown_m3,ghost_m3,id_switches";
  for (const ObjectScore& o : s.objects) out << ",iou_" << o.truth_label;
  for (const ObjectScore& o : s.objects) out << ",track_error_mm_" << o.truth_label;
  out << "\n";
  auto num = [](std::optional<double> v) {
    if (!v) return std::string();
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6g", *v);
    return std::string(buf);
  };
  for (const FrameScore& f : s.per_frame) {
    out << f.frame << "," << num(f.foreground_iou) << "," << num(f.label_precision) << "," << num(f.true_m3) << ","
        << num(f.predicted_m3) << "," << num(f.unknown_m3) << "," << num(f.ghost_m3) << "," << f.id_switches;
    for (const ObjectScore& o : s.objects) {
      const auto it = f.object_iou.find(o.truth_label);
      out << "," << (it == f.object_iou.end() ? "" : num(it->second));
    }
    for (const ObjectScore& o : s.objects) {
      const auto it = f.track_error_mm.find(o.truth_label);
      out << "," << (it == f.track_error_mm.end() ? "" : num(it->second));
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace obscura::eval
