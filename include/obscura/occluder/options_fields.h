// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.h
/// @brief The fields of the occluder options structs by key, for the options tree
///        (core/options_tree.h; config/occluder.yaml is tested against them).
#pragma once

#include "obscura/core/options_tree.h"
#include "obscura/occluder/occluder_integrator.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/occluder/occlusion_prior.h"

namespace obscura {

void VisitOptions(OptionsVisitor& v, OccluderModelOptions& o);
void VisitOptions(OptionsVisitor& v, OccluderMapOptions& o);
void VisitOptions(OptionsVisitor& v, OccluderIntegratorOptions& o);
void VisitOptions(OptionsVisitor& v, OcclusionPriorOptions& o);
void VisitOptions(OptionsVisitor& v, OccluderThresholds& o);

}  // namespace obscura
