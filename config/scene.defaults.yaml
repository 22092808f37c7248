# scene.yaml with every default (docs/scene.md; the code is src/core/scene.cc, LoadScene).
# Keys whose default is derived from the dataset are commented out with the rule that applies.
# Relative paths resolve against the folder of scene.yaml. Units: metres, world +z up.
# tests/core/scene_test.cc loads this file and checks that it equals the built-in defaults.

# name: <the name of the folder holding scene.yaml>
calibration: calib/cameras.yaml          # OpenCV FileStorage YAML (docs/calibration.md)
# cameras: [<every camera of the calibration, in its order>]
frames: "frames/{camera}/{frame:06d}.png"  # or one video per camera, e.g. "frames/{camera}.mp4"
# background: "background/{camera}/{frame:06d}.png"   # default only if background/ exists;
#                                                      # required unless masks are given
# masks: "masks/{camera}/{frame:06d}.png"              # optional; no default (8-bit, 0..255 = probability)
# frame_range: [0, <consecutive frames of the first camera from 0, minus 1>]   # inclusive
# background_range: [0, <background frames of the first camera, minus 1>]      # inclusive
fps: 10                                   # frames per second (> 0)
ground_z: 0.0                             # ground plane z = ground_z
volume:                                   # REQUIRED, no default: the box to reconstruct
  min: [-0.5, -0.5, 0.0]                  #   (example values)
  max: [0.5, 0.5, 1.0]
voxel_size: 0.02                          # finest voxel edge (> 0); voxel ijk centre = ijk * voxel_size
# objects:                                # optional; no default
#   - label: 1                            #   integer >= 1, unique
#     appearance: appearance/1            #   default appearance/<label>
