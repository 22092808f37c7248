// SPDX-License-Identifier: Apache-2.0
/// @file cmd_bench.cc
/// @brief `obscura bench [<scene.yaml> | --preset plaza|courtyard|...] [--frames a:b] [--json]`:
///        per-frame time and peak memory, sparse vs dense, measured in the same run
///        (pipeline/bench.h).
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "command_registry.h"
#include "obscura/core/error.h"
#include "bench_runner.h"
#include "obscura/pipeline/frame_selection.h"

namespace {

std::filesystem::path SelfExecutable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("bench: cannot resolve /proc/self/exe");
  return p;
}

struct BenchArgs {
  std::string scene, preset, frames, work;
  int max_frames = 10;
  int synth_frames = 0;
  bool no_dense = false, json = false, no_masks = false;
  std::vector<std::string> reconstruct_args;
  double dense_limit_mb = 2048;
};

void SetupBench(CLI::App& root) {
  auto* cmd = root.add_subcommand("bench", "Per-frame time and peak memory, sparse vs dense (docs/reconstruct.md)");
  auto a = std::make_shared<BenchArgs>();
  cmd->add_option("scene", a->scene, "scene.yaml to benchmark (or use --preset)");
  cmd->add_option("--preset", a->preset, "Generate this synth preset first (plaza, courtyard, ...)");
  cmd->add_option("--frames", a->frames, "Frames a:b to measure (default: the first --max-frames)");
  cmd->add_option("--max-frames", a->max_frames, "Frames measured by default")->capture_default_str();
  cmd->add_option("--synth-frames", a->synth_frames, "With --preset: frames to generate (default: max-frames)");
  cmd->add_option("--work", a->work, "Work folder (default: /tmp/obscura-bench)");
  cmd->add_option("--dense-limit-mb", a->dense_limit_mb, "Skip dense when its grid would exceed this")->capture_default_str();
  cmd->add_flag("--no-dense", a->no_dense, "Only measure the sparse hull");
  cmd->add_flag("--no-masks", a->no_masks, "Background subtraction even when the scene has masks");
  cmd->add_flag("--json", a->json, "Print JSON");
  cmd->add_option("--reconstruct-arg", a->reconstruct_args,
                  "Extra argument for every `obscura reconstruct` run (repeatable, e.g. --reconstruct-arg=--fusion=robust)");
  cmd->callback([a] {
    if (a->scene.empty() == a->preset.empty()) throw obscura::UsageError("bench: give a scene.yaml or --preset, not both");
    obscura::BenchOptions o;
    o.obscura_binary = SelfExecutable();
    o.work_dir = a->work.empty() ? std::filesystem::temp_directory_path() / "obscura-bench" : std::filesystem::path(a->work);
    o.max_frames = a->max_frames;
    o.dense = !a->no_dense;
    o.dense_memory_limit_mb = a->dense_limit_mb;
    if (a->no_masks) o.reconstruct_args.push_back("--no-masks");
    o.reconstruct_args.insert(o.reconstruct_args.end(), a->reconstruct_args.begin(), a->reconstruct_args.end());
    if (!a->frames.empty()) o.frames = obscura::ParseFrameRange(a->frames);
    std::filesystem::path scene = a->scene;
    if (!a->preset.empty()) {
      int n = a->synth_frames > 0 ? a->synth_frames : (o.frames ? o.frames->last + 1 : a->max_frames);
      scene = obscura::GeneratePreset(a->preset, o, n);
    }
    const obscura::BenchResult r = obscura::RunBench(scene, o);
    if (a->json) std::cout << r.ToJson().dump(2) << "\n";
    else std::cout << r.ToText();
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupBench);
