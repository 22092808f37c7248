// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.cc
/// @brief The volume options structs' fields by key (see options_fields.h).
#include "obscura/volume/options_fields.h"

namespace obscura {

void VisitOptions(OptionsVisitor& v, HullOptions& o) {
  v.Value("coarsest_voxel_size_m", o.coarsest_voxel_size_m);
  v.Value("p_object_prior", o.p_object_prior);
  v.Value("logit_offset", o.logit_offset);
  v.Value("min_views", o.min_views);
  v.Value("p_min_stored", o.p_min_stored);
  v.Value("p_uncertain_low", o.p_uncertain_low);
  v.Value("p_uncertain_high", o.p_uncertain_high);
  v.Value("max_tile_error_p", o.max_tile_error_p);
  v.Value("collapse_leaves", o.collapse_leaves);
  v.Value("dense", o.dense);
  v.Value("threaded", o.threaded);
}

void VisitOptions(OptionsVisitor& v, MeshExportOptions& o) {
  v.Value("isovalue", o.isovalue);
  v.Value("adaptivity", o.adaptivity);
  v.Value("binary", o.binary);
}

}  // namespace obscura
