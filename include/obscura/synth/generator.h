// SPDX-License-Identifier: Apache-2.0
/// @file generator.h
/// @brief `obscura synth`: renders a SynthSpec into a complete dataset with ground truth.
///
/// Output (shared/spec/dataset-format.md): scene.yaml, calib/cameras.yaml, background/, frames/,
/// appearance/<label>/ (when spec.appearance_frames > 0) and gt/ (occupancy/NNNNNN.vdb,
/// occluder.vdb, masks/, silhouettes/, objects.json, meshes/<occluder>.ply), plus
/// contact_sheet.png and synth.json (summary and timings). Every file is written atomically.
///
/// Determinism: all scene randomness (camera colour responses, principal points, people's heights
/// and clothes) comes from one std::mt19937 seeded with spec.seed and drawn in a fixed order;
/// textures and sensor noise are counter-based hashes of (seed, frame, camera, pixel). Parallel
/// rendering therefore gives identical image bytes for any thread count. (OpenVDB files embed a
/// random UUID in their header, so .vdb files are identical in content, not in bytes.)
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "obscura/synth/synth_spec.h"

namespace obscura::synth {

struct SynthOptions {
  std::optional<unsigned> seed;  // overrides spec.seed
  std::optional<int> frames;     // overrides spec.frames
  std::optional<int> background_frames;  // overrides spec.background_frames
  bool contact_sheet = true;     // write <out>/contact_sheet.png
  bool progress = true;          // draw a progress bar (obscura/core/progress.h)

  bool Check(std::string* error) const;
};

struct SynthSummary {
  std::string message = "GenerateDataset was not called.";
  int frames = 0;
  int cameras = 0;
  std::int64_t images_written = 0;
  std::uint64_t rays = 0;          // primary + shadow + silhouette rays
  double render_wall_s = 0.0;      // wall time of the frame loop (render + image formation + writing)
  double total_s = 0.0;
  double cpu_s = 0.0;              // process CPU time (all threads) of the whole call
  double mrays_per_s = 0.0;        // rays / render_wall_s / 1e6
  double mrays_per_cpu_s = 0.0;    // rays / cpu_s / 1e6 (per core; independent of machine load)
  std::int64_t occluder_voxels = 0;
};

/// Renders `spec` into `out_dir` (created if missing; existing files are overwritten).
/// Throws InputError for an invalid spec.
SynthSummary GenerateDataset(const SynthSpec& spec, const std::filesystem::path& out_dir,
                             const SynthOptions& options = {});

}  // namespace obscura::synth
