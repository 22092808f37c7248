# SPDX-License-Identifier: Apache-2.0
# Frozen test set of issue #21: randomized scenes (`obscura synth <preset> --randomize SEED`) that
# were fixed BEFORE any tuning of the evidence. Never tune on these seeds: tune on others (e.g.
# 1-99) and keep a change only if this set agrees. tools/bench_randomized.py runs it.
#
# Sizes are cut to keep the whole set well under 30 minutes on the shared 2-core machine:
# plaza-like and cluster-like at half the image size (360x240, 320x240) and 3 cm voxels,
# courtyard-like at half size (640x360) and 4 cm voxels; 10 frames each, 10 background frames.
# People are then 40-120 px tall (plaza/cluster) and 15-60 px (courtyard). The --multi-object run
# (label accuracy, multi-object / single-label ghost ratio) is made on the cluster-like scenes only
# (the machine's budget); add `multi_object: true` to a scene to get it there too.
defaults: {frames: 10, background_frames: 10}
scenes:
  - {preset: plaza, seed: 1101, image_scale: 0.5, voxel_size: 0.03}
  - {preset: plaza, seed: 1102, image_scale: 0.5, voxel_size: 0.03}
  - {preset: plaza, seed: 1103, image_scale: 0.5, voxel_size: 0.03}
  - {preset: cluster, seed: 2101, image_scale: 0.5, voxel_size: 0.03, multi_object: true}
  - {preset: cluster, seed: 2102, image_scale: 0.5, voxel_size: 0.03, multi_object: true}
  - {preset: cluster, seed: 2103, image_scale: 0.5, voxel_size: 0.03, multi_object: true}
  - {preset: courtyard, seed: 3101, image_scale: 0.5, voxel_size: 0.04}
  - {preset: courtyard, seed: 3102, image_scale: 0.5, voxel_size: 0.04}
  - {preset: courtyard, seed: 3103, image_scale: 0.5, voxel_size: 0.04}
