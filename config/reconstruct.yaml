# Defaults of `obscura reconstruct`: the options tree of obscura::ReconstructOptions
# (include/obscura/pipeline/reconstruct.h; its fields by key: pipeline/options_fields.h).
# `obscura reconstruct --config FILE.yaml` reads a file with these keys (any subset; command-line
# flags override it). Every effective value is written to run.json "parameters" under these keys.
# tests/config/config_defaults_test.cc checks this file key by key against the struct's defaults.
out_dir: ""                  # required (--out)
frames: null                 # [first, last] inclusive (--frames a:b); default: the scene's frame_range
use_masks: true              # silhouettes from the scene's masks when it has them (--no-masks: background subtraction)
models_dir: ""               # background / colour model cache (--models); default <out_dir>/models
meshes: false                # --meshes: frames/NNNNNN/object_1.ply
mesh:                        # MeshExportOptions (volume/mesh_export.h)
  isovalue: 0.5
  adaptivity: 0.0
  binary: true
label_threshold: 0.5         # `label` grid and report: p >= 0.5 (outputs.md)
max_frames_in_flight: 2      # --frames-in-flight: frames in the TBB pipeline at once
report: true                 # --no-report
report_frames: 3             # --report-frames: frames in the contact sheet, evenly spaced
report_thumbnail_width: 320  # pixels per camera image in the contact sheet
evidence:                    # ForegroundEvidenceOptions (appearance/foreground_evidence.h)
  sensor:                    # SilhouetteSensorOptions
    p_detect: 0.9            # --p-detect: P_d of the silhouette sensor (method part A)
    p_object_prior: 0.5      # --prior: p(G = 1), also hull.p_object_prior (must be equal)
    fusion: independent      # --fusion independent|consistent|robust|adaptive (sets hull.logit_offset; adaptive = robust + estimate_view_miss)
    p_view_miss: 0.4         # ε of robust fusion (constant; adaptive estimates it)
  uniform_weight: 0.5        # weight of U in the foreground mixture when object GMMs exist
  estimate_view_miss: false  # --fusion adaptive (auto with background subtraction): ε per view and image region from the data
  view_miss_sample_frames: 12 # frames of the scene's frame_range (evenly spaced) the estimate uses
  view_miss:                 # ViewMissEstimationOptions (appearance/view_miss_estimation.h, docs/appearance.md)
    sample_spacing_m: 0.04   # sample-voxel lattice (about a limb's width)
    max_sample_points: 2000000  # bigger volumes: coarse scan at (V/max)^(1/3), refined to ~sample_spacing_m around what it finds
    initial_p_view_miss: 0.4 # EM start
    min_p_view_miss: 0.02    # clamp of every estimate
    max_p_view_miss: 0.8     # --view-miss-max (0.95 on plaza 40-59: fg 0.637 -> 0.629, docs/reconstruct.md)
    max_iterations: 50
    tolerance: 0.0001        # EM stops when no ε moves more
    min_support_voxels: 50.0 # a view seeing fewer (p-weighted) sample voxels keeps the initial ε
    cell_size_px: 16         # ε per image cell of this size
    cell_prior_voxels: 20.0  # Beta prior of a cell towards its view's ε, in sample voxels
    hierarchical_cell_prior: true  # the prior mean of a cell: its 2x2-pooled coarser cell (recursively up to the view), not the view
    scale_steps: 4           # ε scaled by λ = k/4 · max_scale, the λ with the best reprojection IoU kept
    max_scale: 1.0           # --view-miss-max-scale (1.5 on plaza 40-59: fg 0.637 -> 0.624)
  compensation:              # ColorCompensationOptions; enabled: false = --no-gain-compensation
    enabled: true
    iterations: 2
    inlier_mahalanobis: 3.5
    min_level: 10
    max_level: 245
    min_gain: 0.33
    max_gain: 3.0
    min_inlier_fraction: 0.05
    sample_stride: 4         # sample every n-th row and column
  background_neighborhood_radius_px: 1  # misregistration tolerance of L_∅ (3x3 window); 0 = off
  neighborhood_skip_margin: 5.0  # nats: skip window + shadow where L_∅ already beats any foreground
  shadow:                    # ShadowModelOptions (appearance/shadow_model.h, docs/appearance.md "Shadows")
    enabled: true
    min_attenuation: 0.5     # shadow brightness / background brightness
    max_attenuation: 0.9
    prior: 0.05              # p_s
    extra_sigma: 4.0         # levels
    relit: true              # --no-relit: brightening by 1/0.9..1/0.5 (a static shadow the sun left) is background too
    texture_gate: false      # --shadow-texture 1: no shadow/relit where the frame's texture contradicts the background's (shadow_texture.h)
    texture_window_px: 2     # 5x5 window
    texture_min_snr: 4.0     # background texture variance >= 4 x noise variance, else no test
    texture_min_ncc: 0.5
appearance:                  # AppearanceStoreOptions (appearance/appearance_store.h)
  reuse: true
  skip_outside_volume: true  # likelihood maps only on each camera's footprint of the volume
  background:                # BackgroundModelOptions
    variance_floor: 16.0
    variance_prior_frames: 0.0  # --background-prior-frames: weight of the variance prior (background_variance_prior.h); 0 = off
    min_frames: 2
    frame_stride: 1
  gmm:                       # ColorGmmOptions
    components: 5
    covariance_floor: 16.0
    max_iterations: 100
    epsilon: 1.0e-4
    max_training_samples: 20000
    min_samples_per_component: 10
    lut_bins: 32
    seed: 1
hull:                        # HullOptions (volume/probabilistic_hull.h)
  dense: false               # --dense: evaluate every finest voxel (oracle)
  coarsest_voxel_size_m: 1.28  # --coarsest-voxel
  p_object_prior: 0.5
  logit_offset: 0.0          # derived: evidence.sensor.PriorLogitOffset()
  min_views: 2
  p_min_stored: 0.05
  p_uncertain_low: 0.05
  p_uncertain_high: 0.95
  max_tile_error_p: 0.025
  collapse_leaves: true
  threaded: true
occluder:                    # ReconstructOccluderOptions (pipeline/reconstruct.h; method part B, docs/occluder.md)
  enabled: true              # --no-occluder: no occluder map (part A only)
  use_prior: true            # the hull uses the map's reliable voxels (Sect. 3.1.6; --no-occluder-prior: off), see docs/reconstruct.md
  corroborate_with_view_miss: false  # off: demo reliable recall 0.665 -> 0.101 with it; corroboration of the viewing-line modes with the hull's estimated ε per view and region
  corroborate_with_map: true # ... and with the reliable occluders of the map before each frame (docs/occluder.md)
  every: 1                   # --occluder-every K: update on frames t with t % K == 0 (absolute frame numbers)
  continue_from: ""          # --occluder-map FILE: continue a saved occluder.ot (its model wins; same scene, volume, integrator and resolution, else exit 3)
  map:                       # OccluderMapOptions of a new map (config/occluder.yaml)
    resolution_m: 0.04       # --occluder-resolution
    max_map_mb: 1536         # budget of a new map: resolution doubled while it does not fit (0: none)
    model: {p_occluder_prior: 0.1, p_detect: 0.9, p_false_alarm: 0.05, p_correlation: 0.9, p_dynamic_given_occluder: 0.01}
  integrator: {p_dynamic_min: 0.01, min_views: 3, corroborate: true, p_view_miss: 0.2, chunk_voxels: 1048576,
               threaded: true, batched_tree_insert: true, cull_frusta: true}
  prior: {reliability_min: 0.8, p_occluder_min: 0.5, p_dynamic_given_occluder: 0.01, soft_reliability: false}  # --occluder-prior-soft: p(O) (R - 0.8) / 0.2
  thresholds: {p_threshold: 0.5, reliability_min: 0.8}   # the conservative occluder of run.json and the report
multi_object:                # MultiObjectStageOptions (pipeline/multi_object_stage.h): enabled, label_threshold,
                             # then multiobject::MultiObjectOptions (config/multiobject.yaml, the same keys)
  enabled: false             # --multi-object: labels 1..m and U, tracking, discovery; needs `background`
  label_threshold: 0.5       # derived: = label_threshold
  p_active: 0.55
  decided_empty_p: 0.99
  p_min_stored: 0.01
  discover: true
  absent_labels_to_unknown: true
  blocks: {enabled: true, settled_p: 0.99, fine_passes: 1}
  sensor: {p_detect: 0.9}
  prior: {p_dynamic: 0.5, p_dynamic_inside: 0.75, radius_m: 0.4, sigma_m: 0.2, peak_weight: 4.0, floor_weight: 0.1,
          unlocalized_weight: 1.0, unknown_weight: 1.0}
  dominant: {p_min: 0.01, p_cap: 1.0}
  refined: {dominant_p_max: 0.95, exclusion_m: 0, p_min: 0.01, passes: 3}
  localization: {window_m: 0.5, p_label: 0.5, min_volume_m3: 0.01, column_sum: true}
  discovery: {min_volume_m3: 0.02, track_min_volume_m3: 0.005, boundary_margin_m: 0.3, inside_margin_m: 0.1,
              min_track_frames: 3, max_step_m: 0.4, p_label: 0.5,
              start_window_frames: 5, start_min_volume_m3: 0.01, start_min_height_m: 0.3, start_min_top_m: 1.0,
              start_max_width_m: 1.2, start_max_color_change: 30.0, start_min_view_pixels: 20}  # docs/multiobject.md "Start window"
  appearance:
    p_occluder: 0.5
    min_pixels_per_view: 50
    reid_min_log_ratio: 2.0
    gmm: {components: 5, covariance_floor: 16.0, max_iterations: 100, epsilon: 1.0e-4, max_training_samples: 20000,
          min_samples_per_component: 10, lut_bins: 32, seed: 1}
  hull: {coarsest_voxel_size_m: 1.28, p_object_prior: 0.5, logit_offset: 0.0, min_views: 2, p_min_stored: 0.05,
         p_uncertain_low: 0.05, p_uncertain_high: 0.95, max_tile_error_p: 0.025, collapse_leaves: true, dense: false,
         threaded: true}     # the single-label hull of the active voxels (p_object_prior := prior.p_dynamic)
checkpoint_every: 25         # --checkpoint-every N: checkpoint/ after frames t with (t + 1) % N == 0; 0: never
resume: false                # --resume: continue after the last checkpoint (same options; not with multi_object)
budget:                      # ResourceBudgetOptions (pipeline/resource_budget.h; docs/robustness.md)
  memory_budget_gib: 0       # --memory-budget GIB: refuse a job whose worst-case estimate exceeds it; 0: the physical memory
  max_voxels: 4294967296     # --max-voxels N: refuse a finest lattice with more voxels (2^32); 0: no limit
