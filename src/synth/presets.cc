// SPDX-License-Identifier: Apache-2.0
/// @file presets.cc
/// @brief Built-in scenes as spec YAML (the same format users write; docs/synth.md).
///
/// Layout notes (plaza): the volume is 6 x 6 x 2.2 m; people start outside it and walk in, one
/// walks through the arch, leaves the volume at +y and comes back; another passes behind the
/// bench (legs hidden) and between the pillars; a distractor circles outside the volume at 5 m.
#include <map>

#include "obscura/core/error.h"
#include "obscura/synth/synth_spec.h"

namespace obscura::synth {
namespace {

const char* kTiny = R"(# tiny: a few seconds to generate; used by the tests.
name: tiny
seed: 1
frames: 6
background_frames: 3
appearance_frames: 1
fps: 10
volume: {min: [-1.5, -1.5, 0.0], max: [1.5, 1.5, 2.0]}
voxel_size: 0.04
far_background: {radius: 15, height: 6}
cameras:
  - ring: {count: 4, radius: 4.5, z: 2.2, target: [0, 0, 0.9], start_deg: 20, width: 160, height: 120, hfov_deg: 60}
occluders:
  - name: pillar
    albedo: [0.6, 0.58, 0.55]
    parts:
      - {type: cylinder, center: [0.45, 0.3], z: [0, 2.0], radius: 0.2}
people:
  - path: [[-0.9, -0.5], [1.0, -0.5]]
    speed: 1.2
    height: 1.75
)";

const char* kSinglePillar = R"(# single-pillar: one person walking around one pillar, 8 cameras on a ring.
name: single-pillar
seed: 1
frames: 60
background_frames: 10
appearance_frames: 2
fps: 10
volume: {min: [-2.0, -2.0, 0.0], max: [2.0, 2.0, 2.2]}
voxel_size: 0.02
far_background: {radius: 30, height: 12}
cameras:
  - ring: {count: 8, radius: 5.5, z: 2.5, target: [0, 0, 0.9], start_deg: 10, width: 640, height: 480, hfov_deg: 66}
occluders:
  - name: pillar
    albedo: [0.62, 0.6, 0.56]
    parts:
      - {type: cylinder, center: [0.0, 0.0], z: [0, 2.6], radius: 0.3}
people:
  - circle: {center: [0, 0], radius: 1.15, start_deg: 180}
    speed: 1.1
)";

const char* kDemo = R"(# demo: tools/demo.sh's scene: single-pillar at a resolution that keeps it short (320x240 images,
# 4 cm voxels, 5 fps), one lap of the person around the pillar (36 frames = 7.2 s; the lap takes
# 6.6 s), so every camera sees them pass behind it and the occluder map finds the pillar.
name: demo
seed: 1
frames: 36
background_frames: 6
appearance_frames: 0
fps: 5
volume: {min: [-2.0, -2.0, 0.0], max: [2.0, 2.0, 2.2]}
voxel_size: 0.04
far_background: {radius: 30, height: 12}
cameras:
  - ring: {count: 8, radius: 5.5, z: 2.5, target: [0, 0, 0.9], start_deg: 10, width: 320, height: 240, hfov_deg: 66}
occluders:
  - name: pillar
    albedo: [0.62, 0.6, 0.56]
    parts:
      - {type: cylinder, center: [0.0, 0.0], z: [0, 2.6], radius: 0.3}
people:
  - circle: {center: [0, 0], radius: 1.15, start_deg: 180}
    speed: 1.1
)";

const char* kPlaza = R"(# plaza: 3 people entering over time among pillars, an arch, a bench and a lamp post.
name: plaza
seed: 1
frames: 100
background_frames: 10
appearance_frames: 2
fps: 10
volume: {min: [-3.0, -3.0, 0.0], max: [3.0, 3.0, 2.2]}
voxel_size: 0.02
far_background: {radius: 40, height: 16}
cameras:
  - ring: {count: 9, radius: 7.5, z: 2.8, target: [0, 0, 0.8], start_deg: 5, width: 720, height: 480, hfov_deg: 70}
light: {sun_azimuth_deg: 35, sun_elevation_deg: 48, azimuth_drift_deg_per_s: 0.8, intensity_drift: 0.12}
occluders:
  - name: pillar_a
    albedo: [0.62, 0.60, 0.56]
    parts:
      - {type: cylinder, center: [-1.5, 1.2], z: [0, 2.8], radius: 0.25}
  - name: pillar_b
    albedo: [0.50, 0.50, 0.53]
    parts:
      - {type: cylinder, center: [1.6, -1.4], z: [0, 2.8], radius: 0.3}
  - name: arch            # non-convex: people walk through its opening (x = 0.8, along y)
    albedo: [0.66, 0.44, 0.34]
    parts:
      - {type: box, min: [-0.10, 1.30, 0.00], max: [0.20, 1.70, 1.95]}
      - {type: box, min: [1.40, 1.30, 0.00], max: [1.70, 1.70, 1.95]}
      - {type: box, min: [-0.10, 1.30, 1.95], max: [1.70, 1.70, 2.25]}
  - name: bench           # non-convex: seat on two legs with a backrest
    albedo: [0.45, 0.30, 0.17]
    parts:
      - {type: box, min: [-1.35, -1.90, 0.40], max: [0.15, -1.50, 0.46]}
      - {type: box, min: [-1.30, -1.85, 0.00], max: [-1.20, -1.55, 0.40]}
      - {type: box, min: [0.00, -1.85, 0.00], max: [0.10, -1.55, 0.40]}
      - {type: box, min: [-1.35, -1.93, 0.58], max: [0.15, -1.87, 0.90]}
      - {type: box, min: [-1.30, -1.93, 0.46], max: [-1.22, -1.87, 0.58]}
      - {type: box, min: [0.02, -1.93, 0.46], max: [0.10, -1.87, 0.58]}
  - name: lamp_post
    albedo: [0.18, 0.20, 0.23]
    parts:
      - {type: cylinder, center: [-2.3, 2.3], z: [0, 0.3], radius: 0.12}
      - {type: cylinder, center: [-2.3, 2.3], z: [0, 3.0], radius: 0.06}
      - {type: sphere, center: [-2.3, 2.3, 3.05], radius: 0.18}
people:
  - path: [[-4.2, -0.4], [-0.4, -0.4], [0.8, 0.4], [0.8, 3.8], [2.4, 3.8], [2.4, -0.2], [0.2, -2.2]]
    speed: 1.3
    start_s: 0.0
  - path: [[4.3, -1.0], [2.6, -0.6], [0.0, 0.9], [-1.6, 0.0], [-1.8, -2.3], [-4.5, -2.5]]
    speed: 1.1
    start_s: 2.0
  - path: [[1.0, -4.4], [0.8, -2.0], [0.9, -0.2], [0.8, 1.5], [0.8, 3.8], [-1.0, 4.2]]
    speed: 1.2
    start_s: 4.0
  - circle: {center: [0, 0], radius: 5.0, start_deg: 200}
    speed: 1.0
    distractor: true
)";

const char* kCluster = R"(# cluster: 5 people within a 3 m circle, 8 cameras on a semicircle, no occluder.
name: cluster
seed: 1
frames: 60
background_frames: 10
appearance_frames: 2
fps: 10
volume: {min: [-2.0, -2.0, 0.0], max: [2.0, 2.0, 2.2]}
voxel_size: 0.02
far_background: {radius: 30, height: 12}
cameras:
  - ring: {count: 8, radius: 6.0, z: 2.6, target: [0, 0, 0.9], start_deg: -90, arc_deg: 180, width: 640, height: 480, hfov_deg: 60}
people:
  - path: [[0.0, 0.0]]
    speed: 0
  - circle: {center: [0, 0], radius: 0.75, start_deg: 0}
    speed: 0.8
  - circle: {center: [0, 0], radius: 0.75, start_deg: 180}
    speed: 0.8
  - circle: {center: [0, 0], radius: 1.35, start_deg: 90, clockwise: true}
    speed: 1.1
  - circle: {center: [0, 0], radius: 1.35, start_deg: 270, clockwise: true}
    speed: 1.1
)";

const char* kCourtyard = R"(# courtyard: 40 m x 40 m x 4 m, 12 cameras 1280x720, 8 people, walls and columns.
name: courtyard
seed: 1
frames: 10
background_frames: 5
appearance_frames: 0
fps: 10
volume: {min: [-20.0, -20.0, 0.0], max: [20.0, 20.0, 4.0]}
voxel_size: 0.02
far_background: {radius: 80, height: 25}
cameras:
  - ring: {count: 12, radius: 30.0, z: 8.0, target: [0, 0, 1.0], start_deg: 15, width: 1280, height: 720, hfov_deg: 75}
light: {sun_azimuth_deg: 120, sun_elevation_deg: 40}
occluders:
  - {name: wall_north, parts: [{type: box, min: [-12.0, 8.0, 0.0], max: [4.0, 8.3, 3.0]}]}
  - {name: wall_west, parts: [{type: box, min: [-12.3, -6.0, 0.0], max: [-12.0, 8.3, 3.0]}]}
  - {name: wall_south, albedo: [0.6, 0.5, 0.42], parts: [{type: box, min: [2.0, -10.3, 0.0], max: [14.0, -10.0, 2.5]}]}
  - {name: wall_east, albedo: [0.6, 0.5, 0.42], parts: [{type: box, min: [14.0, -10.3, 0.0], max: [14.3, 2.0, 2.5]}]}
  - {name: low_wall, albedo: [0.4, 0.4, 0.42], parts: [{type: box, min: [-4.0, -3.0, 0.0], max: [4.0, -2.8, 1.2]}]}
  - {name: column_0, parts: [{type: cylinder, center: [-8, 2], z: [0, 4], radius: 0.35}]}
  - {name: column_1, parts: [{type: cylinder, center: [-4, 2], z: [0, 4], radius: 0.35}]}
  - {name: column_2, parts: [{type: cylinder, center: [0, 2], z: [0, 4], radius: 0.35}]}
  - {name: column_3, parts: [{type: cylinder, center: [4, 2], z: [0, 4], radius: 0.35}]}
  - {name: column_4, parts: [{type: cylinder, center: [8, 2], z: [0, 4], radius: 0.35}]}
  - {name: column_5, parts: [{type: cylinder, center: [-8, -6], z: [0, 4], radius: 0.35}]}
  - {name: column_6, parts: [{type: cylinder, center: [-4, -6], z: [0, 4], radius: 0.35}]}
  - {name: column_7, parts: [{type: cylinder, center: [0, -6], z: [0, 4], radius: 0.35}]}
  - {name: column_8, parts: [{type: cylinder, center: [4, -6], z: [0, 4], radius: 0.35}]}
  - {name: column_9, parts: [{type: cylinder, center: [8, -6], z: [0, 4], radius: 0.35}]}
people:
  - {path: [[-20.6, 0.0], [20.0, 0.0]], speed: 1.4}
  - {path: [[5.0, 20.5], [5.0, -20.0]], speed: 1.3}
  - {path: [[-6.0, -8.0], [6.0, -8.0], [6.0, 6.0]], speed: 1.2}
  - {path: [[0.0, 5.0], [-10.0, 5.0]], speed: 1.1}
  - {path: [[10.0, 10.0], [-10.0, -10.0]], speed: 1.3}
  - {circle: {center: [-6.0, -4.0], radius: 1.5}, speed: 1.0}
  - {path: [[2.0, -5.0]], speed: 0}
  - {path: [[-15.0, 12.0], [-2.0, 12.0]], speed: 1.2}
  - {path: [[24.0, -20.0], [24.0, 20.0]], speed: 1.3, distractor: true}
)";

const std::map<std::string, const char*>& Presets() {
  static const std::map<std::string, const char*> presets = {
      {"tiny", kTiny},         {"single-pillar", kSinglePillar}, {"demo", kDemo},
      {"plaza", kPlaza},       {"cluster", kCluster},            {"courtyard", kCourtyard}};
  return presets;
}

}  // namespace

std::vector<std::string> PresetNames() {
  return {"tiny", "single-pillar", "demo", "plaza", "cluster", "courtyard"};
}

std::string PresetYaml(const std::string& name) {
  const auto it = Presets().find(name);
  if (it == Presets().end()) {
    std::string list;
    for (const auto& n : PresetNames()) list += (list.empty() ? "" : ", ") + n;
    throw UsageError("unknown preset '" + name + "' (presets: " + list + ")");
  }
  return it->second;
}

}  // namespace obscura::synth
