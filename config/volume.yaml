# Defaults of the volume module (include/obscura/volume/*.h), 1:1 with its options structs.
# See docs/volume.md for the design and the measured trade-offs. Checked key by key
# (volume/options_fields.h, tests/config/config_defaults_test.cc); in `reconstruct --config` files
# these sections are `hull:` and `mesh:`. The label grid's threshold is reconstruct's label_threshold.
volume:
  hull:                           # HullOptions (probabilistic_hull.h), method part A, eq. (24)
    coarsest_voxel_size_m: 1.28   # coarsest cell (rounded to 2^n finest voxels); levels halve it down to voxel_size
    p_object_prior: 0.5           # p(G = 1) before any view (the pipeline sets it from the sensor's prior)
    logit_offset: 0.0             # added to logit(prior); consistent and robust fusion set it to log(P_d / (1 - P_d))
    min_views: 2                  # voxels seen by fewer views are not inferable: left empty (0 = keep the prior)
    p_min_stored: 0.05            # posteriors below are background (0): the sensor's false-alarm level
    p_uncertain_low: 0.05         # refinement band: cells entirely below become tiles ...
    p_uncertain_high: 0.95        # ... or entirely above; inside the band only narrow cells do
    max_tile_error_p: 0.025       # max |p_tile - p_voxel| of a tile made inside the band
    collapse_leaves: true         # a leaf whose exact values (stored or not) lie within max(max_tile_error_p, p_min_stored) of their midpoint becomes a tile
    dense: false                  # evaluate and store every finest voxel (test oracle / baseline)
    threaded: true                # TBB; the result is identical with false
  mesh:                           # MeshExportOptions (mesh_export.h)
    isovalue: 0.5                 # iso-surface p = 0.5 of p_object_k
    adaptivity: 0.0               # openvdb volumeToMesh adaptivity, 0 = every voxel
    binary: true                  # binary little-endian PLY (false: ASCII)
