// SPDX-License-Identifier: Apache-2.0
/// @file cmd_synth.cc
/// @brief `obscura synth <preset | spec.yaml> <out-dir> [--seed N] [--frames N] [--randomize SEED]
///        [--perturb-calibration D,M[,S]]`: synthetic datasets.
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>

#include "command_registry.h"
#include "obscura/core/error.h"
#include "obscura/synth/generator.h"
#include "obscura/synth/randomize.h"
#include "obscura/synth/perturb_calibration.h"
#include "obscura/synth/synth_spec.h"

namespace {

void SetupSynth(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "synth", "Render a synthetic dataset with ground truth (presets: tiny, single-pillar, demo, plaza, cluster, courtyard)");
  auto spec = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto seed = std::make_shared<long>(-1);
  auto frames = std::make_shared<int>(0);
  auto print_spec = std::make_shared<bool>(false);
  auto no_sheet = std::make_shared<bool>(false);
  auto randomize = std::make_shared<long>(-1);
  auto background_frames = std::make_shared<int>(0);
  auto image_scale = std::make_shared<double>(1.0);
  auto voxel_size = std::make_shared<double>(0.0);
  auto perturb = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("spec", *spec, "Preset name or spec YAML file (docs/synth.md)")->required();
  cmd->add_option("out", *out, "Output dataset folder (required unless --print-spec)");
  cmd->add_option("--seed", *seed, "Random seed (default: the spec's seed)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--frames", *frames, "Number of frames (default: the spec's frames)")->check(CLI::PositiveNumber);
  cmd->add_flag("--print-spec", *print_spec, "Print the preset's spec YAML and exit");
  cmd->add_flag("--no-contact-sheet", *no_sheet, "Do not write contact_sheet.png");
  cmd->add_option("--randomize", *randomize,
                  "Randomize clothing, imaging chain, lighting, layout and people with this seed (docs/synth.md)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--background-frames", *background_frames, "Number of background frames (default: the spec's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--image-scale", *image_scale, "Scale every camera's image size (default 1)")->check(CLI::PositiveNumber);
  cmd->add_option("--voxel-size", *voxel_size, "Ground-truth voxel size in metres (default: the spec's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--perturb-calibration", *perturb,
                  "DEG,METRES[,SEED]: write calib/cameras.yaml with every camera but the first rotated by DEG and "
                  "moved by METRES (random directions); the truth goes to gt/cameras.yaml");
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  cmd->callback([=] {
    if (*print_spec) {
      std::cout << obscura::synth::PresetYaml(*spec);
      return;
    }
    if (out->empty()) throw obscura::UsageError("synth: an output folder is required");
    std::optional<obscura::synth::CalibrationPerturbation> perturbation;
    if (!perturb->empty()) perturbation = obscura::synth::ParseCalibrationPerturbation(*perturb);
    obscura::synth::SynthSpec s = obscura::synth::LoadSynthSpec(*spec);
    if (*randomize >= 0 && *seed >= 0) throw obscura::UsageError("synth: give --seed or --randomize, not both");
    if (*voxel_size > 0) s.volume.voxel_size_m = *voxel_size;
    if (*image_scale != 1.0) obscura::synth::ScaleImages(&s, *image_scale);
    if (*frames > 0) s.frames = *frames;
    if (*background_frames > 0) s.background_frames = *background_frames;
    if (*randomize >= 0) s = obscura::synth::RandomizeSpec(s, static_cast<unsigned>(*randomize));
    obscura::synth::SynthOptions options;
    if (*seed >= 0) options.seed = static_cast<unsigned>(*seed);
    options.contact_sheet = !*no_sheet;
    const auto summary = obscura::synth::GenerateDataset(s, *out, options);
    if (perturbation) obscura::synth::PerturbDatasetCalibration(*out, *perturbation);
    if (*json) {
      std::cout << nlohmann::json{{"out", *out},
                                  {"frames", summary.frames},
                                  {"cameras", summary.cameras},
                                  {"images_written", summary.images_written},
                                  {"occluder_voxels", summary.occluder_voxels},
                                  {"rays", summary.rays},
                                  {"total_s", summary.total_s},
                                  {"cpu_s", summary.cpu_s},
                                  {"render_wall_s", summary.render_wall_s},
                                  {"mrays_per_s", summary.mrays_per_s},
                                  {"mrays_per_cpu_s", summary.mrays_per_cpu_s}}
                       .dump(2)
                << "\n";
      return;
    }
    if (perturbation)
      std::cout << "synth: calib/cameras.yaml perturbed by " << perturbation->rotation_deg << " deg and "
                << perturbation->translation_m << " m (seed " << perturbation->seed << "); truth in gt/cameras.yaml\n";
    std::cout << "synth: wrote " << *out << ": " << summary.frames << " frames x " << summary.cameras << " cameras, "
              << summary.images_written << " images in " << summary.total_s << " s (CPU " << summary.cpu_s << " s)\n"
              << "synth: " << summary.rays / 1e6 << " Mrays (pixel + shadow rays) in " << summary.render_wall_s
              << " s of rendering and writing = " << summary.mrays_per_s << " Mrays/s wall, "
              << summary.mrays_per_cpu_s << " Mrays per CPU second\n";
  });
}

}  // namespace

OBSCURA_REGISTER_COMMAND(SetupSynth);
