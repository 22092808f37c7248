# Static-occluder inference (method part B, Sect. 3.1; docs/occluder.md). Mirrors the options
# structs of include/obscura/occluder/: OccluderMapOptions (with OccluderModelOptions),
# OccluderIntegratorOptions, OcclusionPriorOptions, OccluderThresholds. Values are the defaults,
# checked key by key (occluder/options_fields.h, tests/config/config_defaults_test.cc); in
# `reconstruct --config` files these sections sit under `occluder:` too.
occluder:
  map:                              # OccluderMapOptions (stored in occluder.ot; a continued run reuses them)
    resolution_m: 0.04              # occluder voxel edge, metres (its own lattice, centre = ijk * resolution_m)
    max_map_mb: 1536                # budget of a new map: resolution doubled while lattice voxels x 112 B exceed it (0: none; not stored)
    model:                          # OccluderModelOptions, eqs. (1)-(9)
      p_occluder_prior: 0.1         # P_o: prior p(O), p(Ô), p(Ǒ); value of unknown space
      p_detect: 0.9                 # P_d: p(S=1 | dynamic first)            (eq. 9)
      p_false_alarm: 0.05           # P_fa: p(S=1 | nothing / occluder first) (eq. 8)
      p_correlation: 0.9            # P_c: p(H=1), hull/occluder correlation  (eq. 2)
      p_dynamic_given_occluder: 0.01  # P_Go: p(G=1 | H=1, O=1)               (eq. 5)
  integrator:                       # OccluderIntegratorOptions
    p_dynamic_min: 0.01             # dynamic cells below are empty (the hull's p_min_stored)
    min_views: 3                    # voxels seen by fewer cameras are not inferable (no evidence)
    corroborate: true               # view i uses min(P_G, q_-i): the other views' robust consistent posterior (docs/occluder.md, "Corroboration")
    p_view_miss: 0.2                # ε of the corroboration: one of the other views misses a dynamic cell
    chunk_voxels: 1048576           # evidence computed and added per chunk of lattice rows (scratch bound; result independent)
    threaded: true                  # TBB; results are identical serial or threaded
    batched_tree_insert: true       # chunk into the tree per 16^3 tree block, block rows in parallel (false: voxel by voxel; identical map)
    cull_frusta: true               # visit only the voxels in some view's dynamic frustum (false: every voxel; identical map)
  thresholds:                       # OccluderThresholds: the conservative occluder
    p_threshold: 0.5                # p(O) > this
    reliability_min: 0.8            # R > this (eq. 12, Sect. 5.1.1); R = sum_i min(1, rho_i / P_d) (1 - min(1, sigma_i / P_d)) / max(views that observed X, 4): 3 make X inferable, 1 confirms; sigma_i = max_t (1 - P_Ĝ) P_Ǧ m, the view saw a person through X (docs/occluder.md, "Reliability R")
  prior:                            # OcclusionPriorOptions, Sect. 3.1.6 (BuildViewOcclusion, FrontOccluderBuffer)
    reliability_min: 0.8            # only reliable voxels act as occluders
    p_occluder_min: 0.5             # reliable voxels below this p(O) are not splatted; p_front = max p(O) of the first layer (one resolution_m deep)
    soft_reliability: false         # p(O) weighted by (R - reliability_min) / (1 - reliability_min) (--occluder-prior-soft)
    p_dynamic_given_occluder: 0.01  # P_go: p(G=1 | O=1) at X
