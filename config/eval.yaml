# SPDX-License-Identifier: Apache-2.0
# Defaults of `obscura eval` (obscura::eval::EvalOptions, include/obscura/eval/evaluate.h).
# The values are compiled in (eval/options_fields.h lists the keys); the CLI flags named below
# override them. tests/config/config_defaults_test.cc checks this file key by key.

# Predicted foreground farther than this from every true object voxel (centre to centre,
# Euclidean) is ghost volume, metres.                                   --ghost-distance
ghost_distance_m: 0.10

occluder:
  # Raw predicted occluder: p_occluder > p_occluder.
  p_occluder: 0.5
  # Reliable predicted occluder: additionally reliability > reliability (eq. 12 of the method).
  reliability: 0.8

# Frames to score, inclusive; null = the scene's frame_range.          --frames FIRST:LAST
frames: null

# Score occluder/occluder.vdb against gt/occluder.vdb.                  --no-occluder
score_occluder: true

# TBB over frames and occluder voxels (results do not depend on it).
threaded: true
