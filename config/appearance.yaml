# Defaults of the appearance module (include/obscura/appearance/*.h), 1:1 with its options structs.
# Colour units are 8-bit levels (0..255 per channel) everywhere; densities are per level^3, so the
# uniform model U is 1/256^3 (log -16.636). See docs/appearance.md for why each value is what it is.
# Checked key by key (appearance/options_fields.h, tests/config/config_defaults_test.cc); in
# `reconstruct --config` files `store` is `appearance:` and `evidence` is `evidence:`.
appearance:
  store:                            # AppearanceStoreOptions (appearance_store.h)
    reuse: true                     # reuse saved models under <cache_dir> when they still match
    skip_outside_volume: true       # likelihood maps only on each camera's footprint of the volume; "background" outside
    background:                     # BackgroundModelOptions (background_model.h)
      variance_floor: 16.0          # level^2 (σ >= 4): sensor noise + JPEG / codec error
      variance_prior_frames: 0.0    # few background frames: shrinkage weight, frames (background_variance_prior.h); 0 = off
      min_frames: 2                 # fewest background frames accepted
      frame_stride: 1               # use every n-th frame of background_range
    gmm:                            # ColorGmmOptions (color_gmm.h): per view and object
      components: 5                 # k of the mixture
      covariance_floor: 16.0        # level^2, floor on every covariance eigenvalue
      max_iterations: 100           # EM iterations at most
      epsilon: 1.0e-4               # EM relative log-likelihood change that stops it
      max_training_samples: 20000   # deterministic random subset of larger pixel sets
      min_samples_per_component: 10 # fewer training pixels than k * this -> InputError
      lut_bins: 32                  # colour table (B+1)^3 nodes, trilinear; 0 = direct evaluation
      seed: 1                       # subset, dequantization noise and k-means start
  evidence:                         # ForegroundEvidenceOptions (foreground_evidence.h)
    sensor:                         # SilhouetteSensorOptions (silhouette_sensor.h)
      p_detect: 0.9                 # P_d of the silhouette sensor (method part A)
      p_object_prior: 0.5           # p(G = 1) before any view
      fusion: independent           # independent (eq. 24) | consistent | robust (docs/volume.md "Robust view fusion")
      p_view_miss: 0.4              # ε of robust fusion: a view is uninformative about a voxel with probability ε (1 - per-view recall)
    compensation:                   # ColorCompensationOptions (color_compensation.h)
      enabled: true                 # per-frame, per-camera colour gain on the background mean
      iterations: 2                 # inlier re-estimations after the all-pixel median
      inlier_mahalanobis: 3.5       # inlier gate over 3 channels (χ²_3 99 % = 3.37)
      min_level: 10.0               # usable pixels: model and frame within [min, max] levels
      max_level: 245.0
      min_gain: 0.33                # accepted gain range per channel
      max_gain: 3.0
      min_inlier_fraction: 0.05     # fewer inliers -> identity gain, valid = false
      sample_stride: 4              # sample every n-th row and column
    background_neighborhood_radius_px: 1  # misregistration tolerance of L_∅ (3x3 window); 0 = off
    neighborhood_skip_margin: 5.0   # nats: skip window + shadow where L_∅ already beats any foreground
    shadow:                         # ShadowModelOptions (shadow_model.h): shadows as background
      enabled: true                 # plaza: evidence IoU 0.46 -> 0.77 (docs/appearance.md)
      min_attenuation: 0.5          # shadow brightness / background brightness, range
      max_attenuation: 0.9
      prior: 0.05                   # p_s: prior of a background pixel being shadowed
      extra_sigma: 4.0              # levels: extra per-channel σ in shadow (ambient colour)
      relit: true                   # also brightening by 1/max..1/min attenuation (a static shadow the sun left)
      texture_gate: false           # refuse shadow/relit where the texture contradicts the background's (shadow_texture.h)
      texture_window_px: 2
      texture_min_snr: 4.0
      texture_min_ncc: 0.5
    uniform_weight: 0.5             # w_U of the foreground mixture when object GMMs exist
    estimate_view_miss: false       # --fusion adaptive (auto with background subtraction): ε per view and image region from the data
    view_miss_sample_frames: 12     # frames of the scene's frame_range (evenly spaced) the estimate uses
    view_miss:                      # ViewMissEstimationOptions (appearance/view_miss_estimation.h, docs/appearance.md)
      sample_spacing_m: 0.04        # sample-voxel lattice (about a limb's width)
      max_sample_points: 2000000  # bigger volumes: coarse scan at (V/max)^(1/3), refined to ~sample_spacing_m around what it finds
      initial_p_view_miss: 0.4      # EM start
      min_p_view_miss: 0.02         # clamp of every estimate
      max_p_view_miss: 0.8
      max_iterations: 50
      tolerance: 0.0001             # EM stops when no ε moves more
      min_support_voxels: 50.0      # a view seeing fewer (p-weighted) sample voxels keeps the initial ε
      cell_size_px: 16              # ε per image cell of this size
      cell_prior_voxels: 20.0       # Beta prior of a cell, in sample voxels
      hierarchical_cell_prior: true # prior mean: the 2x2-pooled coarser cell's rate, recursively up to the view (false: the view's ε)
      scale_steps: 4                # ε scaled by λ = k/4 · max_scale, the λ with the best reprojection IoU kept
      max_scale: 1.0
