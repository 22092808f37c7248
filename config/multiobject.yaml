# Defaults of obscura::multiobject::MultiObjectOptions (include/obscura/multiobject/*.h), 1:1 with
# its options tree (multiobject/options_fields.h); tests/config/config_defaults_test.cc checks it
# key by key. In `reconstruct --config` files these keys sit under `multi_object:`.
# See docs/multiobject.md for the meaning of each value and why it has this default.
multiobject:
  p_active: 0.55          # voxels where the caller's single-label hull p >= this are evaluated (majority of views); MO labels no voxel outside them
  decided_empty_p: 0.99   # voxels with p(∅) >= this after coarse / a refinement pass are final ∅ and dropped; 1 = off
  p_min_stored: 0.01      # output grids: smaller posteriors are background (0)
  discover: true          # create labels from U (Sect. 4.3)
  absent_labels_to_unknown: true   # a label localized as absent ("lost") gives its posterior to U in the outputs
  blocks:                 # coarse-to-fine labels on 2x2x2 blocks (block_inference.h, docs step 4)
    enabled: true         # false = every active voxel at voxel resolution (the paper)
    settled_p: 0.99       # a block is final when its argmax p >= this and its 26 neighbours share the argmax
    fine_passes: 1        # voxel-resolution passes over the voxels of unsettled blocks
  sensor:
    p_detect: 0.9         # P_d of d_l(S)
  prior:                  # p(G), Sect. 4.2 cylindrical soft prior
    p_dynamic: 0.5        # p(G != empty) away from localized objects
    p_dynamic_inside: 0.75  # p(G != empty) inside a localized object's cylinder
    radius_m: 0.4
    sigma_m: 0.2
    peak_weight: 4.0
    floor_weight: 0.1
    unlocalized_weight: 1.0
    unknown_weight: 1.0
  dominant:
    p_min: 0.01           # labels below this are not splatted into the dominant buffers
    p_cap: 1.0            # splatted as min(p, p_cap); 1 = the paper's max (0.95 cost precision, docs)
  refined:
    dominant_p_max: 0.95  # cap on the prior P_i^k of a dominant voxel (eq. 14)
    exclusion_m: 0        # 0 = 0.75 voxel: dominant voxels this close to X's depth are X itself
    p_min: 0.01
    passes: 3             # dominant voxels re-extracted from the previous refined pass
  localization:
    window_m: 0.5         # sliding window side
    p_label: 0.5
    min_volume_m3: 0.01   # a label is present ("tracked") from this volume
    column_sum: true      # ground map = column sums of p_k (expected volume); false = the paper's column maxima
  discovery:
    min_volume_m3: 0.02   # largest U volume on the candidate's track (a 20 kg child; docs/multiobject.md)
    track_min_volume_m3: 0.005
    boundary_margin_m: 0.3
    inside_margin_m: 0.1
    min_track_frames: 3
    max_step_m: 0.4
    p_label: 0.5
    start_window_frames: 5       # people present at the run's (chunk's) start: candidates first seen in its first 5 frames need no boundary (issue 22); 0 = off
    start_min_volume_m3: 0.01    # start criterion 1': largest U volume on the track (= localization.min_volume_m3; far people's U is their torso)
    start_min_height_m: 0.3      # start criterion 2a: z extent of the U component
    start_min_top_m: 1.0         # 2a: top of the U component above the floor (shoulders; not shadows, bags)
    start_max_width_m: 1.2       # 2a: larger side of its xy bounding box (one person, not a group)
    start_max_color_change: 30.0 # 2b: per-step change of the per-view mean colour (median over views, BGR levels)
    start_min_view_pixels: 20    # 2b: views with fewer unoccluded pixels are not compared
  appearance:
    p_occluder: 0.5
    min_pixels_per_view: 50
    reid_min_log_ratio: 2.0   # nats per pixel against U
    gmm:                      # ColorGmmOptions (config/appearance.yaml explains each)
      components: 5
      covariance_floor: 16.0
      max_iterations: 100
      epsilon: 1.0e-4
      max_training_samples: 20000
      min_samples_per_component: 10
      lut_bins: 32
      seed: 1
  hull:                       # HullOptions (config/volume.yaml explains each; p_object_prior := prior.p_dynamic at use)
    coarsest_voxel_size_m: 1.28
    p_object_prior: 0.5
    logit_offset: 0.0
    min_views: 2
    p_min_stored: 0.05
    p_uncertain_low: 0.05
    p_uncertain_high: 0.95
    max_tile_error_p: 0.025
    collapse_leaves: true
    dense: false
    threaded: true
