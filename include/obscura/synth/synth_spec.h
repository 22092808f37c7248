// SPDX-License-Identifier: Apache-2.0
/// @file synth_spec.h
/// @brief Description of a synthetic scene: cameras, lighting, occluders, people, image effects.
///
/// One struct (SynthSpec) is the single source of every parameter of `obscura synth`. It is read
/// from a spec YAML (docs/synth.md documents every key and its default; an unknown key is an
/// error naming the file and the key). The built-in presets (`tiny`, `single-pillar`, `plaza`,
/// `cluster`, `courtyard`) are spec YAML texts compiled into the library and parsed by the same
/// code, so a preset is also a worked example of the format (`obscura synth --print-spec plaza`).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "obscura/core/volume_spec.h"
#include "obscura/synth/primitive.h"

namespace obscura::synth {

/// One camera, placed by position and look-at target (world, metres).
struct CameraSpec {
  std::string name;
  Eigen::Vector3d position_m = Eigen::Vector3d(5, 0, 2.5);
  Eigen::Vector3d target_m = Eigen::Vector3d(0, 0, 0.9);
  int width = 640;
  int height = 480;
  double hfov_deg = 65.0;  // horizontal field of view
  double roll_deg = 0.0;   // rotation of the image about the optical axis (clockwise in the image)
  std::optional<double> k1, k2;  // radial distortion of this camera; unset: imaging.k1 / k2
};

/// A static occluder: a named union of primitives (non-convex unions allowed: arch, bench).
struct OccluderSpec {
  std::string name;
  std::vector<Primitive> parts;
  Eigen::Vector3d albedo = Eigen::Vector3d(0.55, 0.53, 0.50);  // linear RGB in [0, 1]
};

/// A walking person (or, with distractor = true, someone walking outside the volume).
struct PersonSpec {
  std::vector<Eigen::Vector2d> path_m;  // ground-plane waypoints (x, y); one waypoint = standing
  bool loop = false;                    // close the path and walk it repeatedly
  double speed_mps = 1.2;               // walking speed
  double start_s = 0.0;                 // time at which the person appears at the first waypoint
  double height_m = 0.0;                // 0: drawn from [1.60, 1.90] with the seed
  Eigen::Vector3d shirt = Eigen::Vector3d::Constant(-1);     // < 0: distinct colour from the seed
  Eigen::Vector3d trousers = Eigen::Vector3d::Constant(-1);  // < 0: from the seed
  bool distractor = false;  // not an object of the scene (no appearance data); still labelled in gt
};

/// Sun + ambient light with slow drift (the illumination changes the background model must absorb).
struct LightSpec {
  double sun_azimuth_deg = 35.0;     // direction towards the sun, from +x towards +y
  double sun_elevation_deg = 50.0;
  double sun_intensity = 1.6;        // linear radiance scale of direct light
  double ambient = 0.45;             // sky/ambient light (unshadowed)
  double azimuth_drift_deg_per_s = 0.8;  // sun moves (shadows rotate) over the sequence
  double intensity_drift = 0.12;     // relative amplitude of the slow sun intensity change
  double intensity_period_s = 23.0;  // its period
  // Passing clouds: the direct light is dimmed by up to `clouds` (0: none) under a value-noise
  // cloud field of `cloud_size_m` cells drifting at `cloud_speed_mps` towards `cloud_heading_deg`.
  double clouds = 0.0;
  double cloud_size_m = 8.0;
  double cloud_speed_mps = 2.0;
  double cloud_heading_deg = 0.0;

  bool Check(std::string* error) const;
};

/// Image formation: per-camera colour response, blur, noise, JPEG artefacts, lens distortion.
struct ImagingSpec {
  double gain_jitter = 0.12;     // per camera and channel: gain = 1 + U(-j, j)
  double gamma = 2.2;            // display gamma; per camera gamma * (1 + U(-gamma_jitter, +))
  double gamma_jitter = 0.06;
  double exposure = 0.8;         // global exposure applied before the gamma curve
  double blur_sigma_px = 0.6;    // Gaussian blur of the optics (0: off)
  double noise_sigma = 2.0;      // sensor noise, 8-bit grey levels (0: off)
  int jpeg_quality = 0;          // 1..100: add JPEG artefacts at this quality; 0: off
  double k1 = 0.0, k2 = 0.0;     // radial distortion of every camera (written into cameras.yaml dist)
  double principal_jitter_px = 2.0;  // principal point offset U(-j, j) per camera
  // White balance drift: per camera and channel, gain *= 1 + wb_drift * sin(2 pi t / period + phase)
  // with a period drawn in [0.5, 1.5] * wb_drift_period_s and a random phase (0: off).
  double wb_drift = 0.0;
  double wb_drift_period_s = 6.0;
  double vignetting = 0.0;  // radiance *= 1 - vignetting * (r / r_corner)^2, r from the image centre
  double black_level = 0.0;  // per camera U(0, black_level) 8-bit levels: v = b + (255 - b) / 255 * v

  bool Check(std::string* error) const;
};

struct SynthSpec {
  std::string name = "synth";
  std::string source;  // where it came from (preset name or file), for messages
  unsigned seed = 1;
  int frames = 60;
  int background_frames = 10;
  int appearance_frames = 0;  // per object and camera; 0: no appearance/ data
  double fps = 10.0;
  VolumeSpec volume;          // scene volume; volume.min_m.z() must be 0 (the ground)
  double far_radius_m = 40.0; // textured far background: a cylinder of this radius around 0
  double far_height_m = 14.0;
  double ground_tile_m = 0.6; // paving tile size of the ground texture
  std::vector<CameraSpec> cameras;
  LightSpec light;
  ImagingSpec imaging;
  std::vector<OccluderSpec> occluders;
  std::vector<PersonSpec> people;

  /// Throws nothing; returns false with a message naming the offending field.
  bool Check(std::string* error) const;
};

/// Names of the built-in presets.
std::vector<std::string> PresetNames();
/// The spec YAML text of a preset; throws UsageError for an unknown name.
std::string PresetYaml(const std::string& name);
/// Parses spec YAML text. `source` names the file (or preset) in error messages. Throws
/// InputError naming source and key on any unknown key, wrong type or invalid value.
SynthSpec ParseSynthSpec(const std::string& yaml_text, const std::string& source);
/// A preset name or a path to a spec YAML file.
SynthSpec LoadSynthSpec(const std::string& preset_or_path);

}  // namespace obscura::synth
