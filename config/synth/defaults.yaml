# SPDX-License-Identifier: Apache-2.0
# Defaults of the synth spec YAML (include/obscura/synth/synth_spec.h: SynthSpec, CameraSpec,
# LightSpec, ImagingSpec, OccluderSpec, PersonSpec). Every key below may be omitted from a spec;
# `volume` and `cameras` are required. The built-in presets are printed by
#   obscura synth --print-spec <tiny|single-pillar|demo|plaza|cluster|courtyard>
name: synth
seed: 1                     # std::mt19937 seed of all scene randomness (override: --seed)
frames: 60                  # frames 0..frames-1 (override: --frames)
background_frames: 10       # frames of the empty scene (lighting of frame 0, fresh noise each)
appearance_frames: 0        # per person and camera: the person alone + mask; 0 = no appearance/
fps: 10
volume: {min: [-3, -3, 0], max: [3, 3, 2.2]}   # REQUIRED; min z must be 0 (the ground)
voxel_size: 0.02            # metres, lattice of gt/occupancy and gt/occluder.vdb
far_background: {radius: 40, height: 14}       # textured facades on a cylinder around the origin
ground_tile: 0.6            # paving tile size, metres
cameras:                    # REQUIRED: rings and/or single cameras, named cam00, cam01, ... in order
  - ring: {count: 8, radius: 6, z: 2.5, center: [0, 0], target: [0, 0, 0.9], start_deg: 0,
           arc_deg: 360, width: 640, height: 480, hfov_deg: 65}
  # - {name: top, position: [x, y, z], target: [0, 0, 0.9], width: 640, height: 480, hfov_deg: 65}
light:
  sun_azimuth_deg: 35       # direction towards the sun, from +x towards +y
  sun_elevation_deg: 50
  sun_intensity: 1.6
  ambient: 0.45
  azimuth_drift_deg_per_s: 0.8   # shadows rotate slowly over the sequence
  intensity_drift: 0.12          # relative amplitude of the slow sun intensity change
  intensity_period_s: 23.0
imaging:
  gain_jitter: 0.12         # per camera and channel gain 1 + U(-j, j): cameras are not colour calibrated
  gamma: 2.2
  gamma_jitter: 0.06        # per camera gamma * (1 + U(-j, j))
  exposure: 0.8
  blur_sigma_px: 0.6        # optics blur
  noise_sigma: 2.0          # additive sensor noise, grey levels
  jpeg_quality: 0           # 1..100 adds JPEG artefacts; 0 = off
  k1: 0.0                   # radial distortion written into cameras.yaml (dist = k1 k2 0 0 0)
  k2: 0.0
  principal_jitter_px: 2.0
occluders: []               # - {name, albedo: [r, g, b], parts: [{type: cylinder|box|sphere|capsule, ...}]}
people: []                  # - {path: [[x, y], ...] | circle: {...}, loop, speed: 1.2, start_s: 0,
                            #    height: 0 (random 1.6..1.9), shirt, trousers, distractor: false}
