// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.cc
/// @brief eval's options fields by key (see options_fields.h).
#include "obscura/eval/options_fields.h"

namespace obscura::eval {

void VisitOptions(OptionsVisitor& v, OccluderThresholds& o) {
  v.Value("p_occluder", o.p_occluder);
  v.Value("reliability", o.reliability);
}

void VisitOptions(OptionsVisitor& v, EvalOptions& o) {
  v.Value("ghost_distance_m", o.ghost_distance_m);
  Section(v, "occluder", o.occluder);
  FrameRangeField(v, "frames", o.frames);
  v.Value("score_occluder", o.score_occluder);
  v.Value("threaded", o.threaded);
}

}  // namespace obscura::eval
