// SPDX-License-Identifier: Apache-2.0
/// @file bench.cc
/// @brief Sparse vs dense reconstruction benchmark, one child process per configuration.
#include "bench_runner.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "obscura/core/error.h"
#include "obscura/core/options_error.h"
#include "obscura/pipeline/frame_selection.h"

extern char** environ;

namespace obscura {
namespace fs = std::filesystem;

bool BenchOptions::Check(std::string* error) const {
  if (obscura_binary.empty()) {
    *error = "obscura_binary is required";
    return false;
  }
  if (work_dir.empty()) {
    *error = "work_dir is required";
    return false;
  }
  if (max_frames < 1) {
    *error = "max_frames must be >= 1, got " + std::to_string(max_frames);
    return false;
  }
  if (!(dense_memory_limit_mb > 0)) {
    *error = "dense_memory_limit_mb must be > 0";
    return false;
  }
  return true;
}

double DenseGridMemoryMb(long long voxels) { return voxels * 4.0 * 1.06 / (1024.0 * 1024.0); }

int RunProcess(const fs::path& binary, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv_s{binary.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + binary.string());
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

namespace {

std::string Tail(const fs::path& log, size_t n = 2000) {
  std::ifstream in(log);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s.size() > n ? s.substr(s.size() - n) : s;
}

BenchMode RunMode(const std::string& name, const fs::path& scene_file, const FrameRange& frames,
                  const BenchOptions& options) {
  BenchMode m;
  m.name = name;
  const fs::path out = options.work_dir / ("run-" + name);
  const fs::path log = options.work_dir / ("run-" + name + ".log");
  std::error_code ec;
  fs::remove_all(out, ec);
  fs::remove(log, ec);
  std::vector<std::string> args{"-q", "reconstruct", scene_file.string(), "--out", out.string(), "--frames",
                                FormatFrameRange(frames), "--no-report", "--models",
                                (options.work_dir / "models").string()};
  if (name == "dense") args.push_back("--dense");
  args.insert(args.end(), options.reconstruct_args.begin(), options.reconstruct_args.end());
  const int rc = RunProcess(options.obscura_binary, args, log);
  if (rc != 0) throw std::runtime_error("bench: " + name + " run failed (exit " + std::to_string(rc) + "), log " +
                                        log.string() + ":\n" + Tail(log));
  std::ifstream in(out / "run.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  m.ran = true;
  m.per_frame_median_s = j.at("timing").at("per_frame_median_s").get<double>();
  m.frames_per_s = j.at("timing").at("frames_per_s").get<double>();
  m.total_s = j.at("timing").at("total_s").get<double>();
  m.hull_s_per_frame = j.at("timing").at("stages").at("hull").get<double>() / std::max(1, frames.Count());
  m.peak_rss_mb = j.at("peak_rss_mb").get<double>();
  m.grid_memory_median_mb = j.at("voxels").at("grid_memory_median_mb").get<double>();
  m.active_voxels_median = j.at("voxels").at("active_median").get<double>();
  return m;
}

nlohmann::json ModeJson(const BenchMode& m) {
  return {{"ran", m.ran},
          {"note", m.note},
          {"per_frame_median_s", m.per_frame_median_s},
          {"frames_per_s", m.frames_per_s},
          {"hull_s_per_frame", m.hull_s_per_frame},
          {"peak_rss_mb", m.peak_rss_mb},
          {"grid_memory_median_mb", m.grid_memory_median_mb},
          {"active_voxels_median", m.active_voxels_median},
          {"total_s", m.total_s}};
}

}  // namespace

fs::path GeneratePreset(const std::string& preset, const BenchOptions& options, int synth_frames) {
  const fs::path dir = options.work_dir / ("preset-" + preset + (synth_frames > 0 ? "-" + std::to_string(synth_frames) : ""));
  if (fs::exists(dir / "scene.yaml")) return dir / "scene.yaml";
  fs::create_directories(options.work_dir);
  const fs::path log = options.work_dir / ("synth-" + preset + ".log");
  std::vector<std::string> args{"-q", "synth", preset, dir.string(), "--no-contact-sheet"};
  if (synth_frames > 0) {
    args.push_back("--frames");
    args.push_back(std::to_string(synth_frames));
  }
  const int rc = RunProcess(options.obscura_binary, args, log);
  if (rc != 0) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    throw InputError("bench: `obscura synth " + preset + "` failed (exit " + std::to_string(rc) + "):\n" + Tail(log));
  }
  return dir / "scene.yaml";
}

namespace {

openvdb::FloatGrid::Ptr ReadPObject(const fs::path& file) {
  openvdb::io::File f(file.string());
  f.open(false);
  openvdb::GridBase::Ptr base = f.readGrid("p_object_1");
  f.close();
  openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid) throw std::runtime_error("bench: " + file.string() + ": p_object_1 is not a float grid");
  return grid;
}

/// IoU of the p >= 0.5 sets and max |dp| of the sparse and dense dynamic.vdb of a few frames. The
/// dense grid has every voxel of the volume active, so its active voxels are the volume.
void CompareSparseDense(const fs::path& work_dir, const FrameRange& frames, BenchResult* r) {
  openvdb::initialize();
  const int count = std::min(5, frames.Count());
  double worst_iou = 1.0, worst_dp = 0.0;
  for (int n = 0; n < count; ++n) {
    const int frame = count == 1 ? frames.first : frames.first + n * (frames.Count() - 1) / (count - 1);
    char name[16];
    std::snprintf(name, sizeof(name), "%06d", frame);
    const openvdb::FloatGrid::Ptr sparse = ReadPObject(work_dir / "run-sparse" / "frames" / name / "dynamic.vdb");
    const openvdb::FloatGrid::Ptr dense = ReadPObject(work_dir / "run-dense" / "frames" / name / "dynamic.vdb");
    auto acc = sparse->getConstAccessor();
    long inter = 0, uni = 0;
    for (auto it = dense->cbeginValueOn(); it; ++it) {
      const float pd = *it;
      if (it.isTileValue()) {  // dense grids have no tiles; if one had, compare voxel by voxel
        openvdb::CoordBBox bb;
        it.getBoundingBox(bb);
        for (auto c = bb.begin(); c; ++c) {
          const float ps = acc.getValue(*c);
          worst_dp = std::max(worst_dp, static_cast<double>(std::abs(ps - pd)));
          inter += ps >= 0.5f && pd >= 0.5f;
          uni += ps >= 0.5f || pd >= 0.5f;
        }
        continue;
      }
      const float ps = acc.getValue(it.getCoord());
      worst_dp = std::max(worst_dp, static_cast<double>(std::abs(ps - pd)));
      inter += ps >= 0.5f && pd >= 0.5f;
      uni += ps >= 0.5f || pd >= 0.5f;
    }
    worst_iou = std::min(worst_iou, uni ? static_cast<double>(inter) / uni : 1.0);
  }
  r->agreement_iou = worst_iou;
  r->agreement_max_dp = worst_dp;
  r->agreement_frames = count;
}

}  // namespace

BenchResult RunBench(const fs::path& scene_file, const BenchOptions& options) {
  CheckOptions(options, "bench");
  SceneLoadOptions load;
  load.check_images = false;
  const Scene scene = LoadScene(scene_file, load);
  BenchResult r;
  r.scene = scene.name.empty() ? scene_file.string() : scene.name;
  r.lattice_voxels = scene.volume.VoxelCount();
  r.cameras = static_cast<int>(scene.cameras.size());
  r.frames = options.frames.value_or(
      FrameRange{scene.frame_range.first, std::min(scene.frame_range.last, scene.frame_range.first + options.max_frames - 1)});
  ValidateFrameRange(scene, r.frames);
  fs::create_directories(options.work_dir);
  r.sparse = RunMode("sparse", scene_file, r.frames, options);
  r.dense.name = "dense";
  const double dense_mb = DenseGridMemoryMb(r.lattice_voxels);
  if (!options.dense) {
    r.dense.note = "not requested";
  } else if (dense_mb > options.dense_memory_limit_mb) {
    char buf[256];
    std::snprintf(buf, sizeof(buf), "skipped: a dense grid of %lld voxels needs ~%.0f MiB > limit %.0f MiB",
                  r.lattice_voxels, dense_mb, options.dense_memory_limit_mb);
    r.dense.note = buf;
  } else {
    r.dense = RunMode("dense", scene_file, r.frames, options);
  }
  if (r.dense.ran) {
    r.hull_time_ratio = r.sparse.hull_s_per_frame > 0 ? r.dense.hull_s_per_frame / r.sparse.hull_s_per_frame : 0;
    CompareSparseDense(options.work_dir, r.frames, &r);
    r.time_ratio = r.sparse.per_frame_median_s > 0 ? r.dense.per_frame_median_s / r.sparse.per_frame_median_s : 0;
    r.rss_ratio = r.sparse.peak_rss_mb > 0 ? r.dense.peak_rss_mb / r.sparse.peak_rss_mb : 0;
    r.grid_memory_ratio =
        r.sparse.grid_memory_median_mb > 0 ? r.dense.grid_memory_median_mb / r.sparse.grid_memory_median_mb : 0;
  }
  return r;
}

nlohmann::json BenchResult::ToJson() const {
  return {{"command", "bench"},
          {"scene", scene},
          {"lattice_voxels", lattice_voxels},
          {"cameras", cameras},
          {"frames", {frames.first, frames.last}},
          {"sparse", ModeJson(sparse)},
          {"dense", ModeJson(dense)},
          {"dense_over_sparse",
           {{"time", time_ratio}, {"hull_time", hull_time_ratio}, {"peak_rss", rss_ratio}, {"grid_memory", grid_memory_ratio}}},
          {"sparse_vs_dense",
           {{"frames_compared", agreement_frames}, {"iou_min", agreement_iou}, {"max_abs_dp", agreement_max_dp}}}};
}

std::string BenchResult::ToText() const {
  std::ostringstream s;
  char buf[512];
  std::snprintf(buf, sizeof(buf), "bench %s: %d cameras, %lld voxels, frames %d..%d\n", scene.c_str(), cameras,
                lattice_voxels, frames.first, frames.last);
  s << buf;
  s << "  mode     per-frame median   frames/s   hull/frame   peak RSS    grid (median)   active voxels\n";
  for (const BenchMode* m : {&sparse, &dense}) {
    if (!m->ran) {
      s << "  " << m->name << "    " << m->note << "\n";
      continue;
    }
    std::snprintf(buf, sizeof(buf), "  %-7s  %10.3f s       %7.2f   %8.3f s   %7.0f MB   %9.1f MB    %12.0f\n",
                  m->name.c_str(), m->per_frame_median_s, m->frames_per_s, m->hull_s_per_frame, m->peak_rss_mb,
                  m->grid_memory_median_mb, m->active_voxels_median);
    s << buf;
  }
  if (dense.ran) {
    std::snprintf(buf, sizeof(buf), "  dense / sparse: time %.1fx, hull %.1fx, peak RSS %.1fx, grid memory %.1fx\n",
                  time_ratio, hull_time_ratio, rss_ratio, grid_memory_ratio);
    s << buf;
    std::snprintf(buf, sizeof(buf), "  sparse vs dense (%d frames): IoU(p >= 0.5) min %.4f, max |dp| %.4f\n",
                  agreement_frames, agreement_iou, agreement_max_dp);
    s << buf;
  }
  return s.str();
}

}  // namespace obscura
