// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.h
/// @brief The fields of the multi-object options structs by key, for the options tree
///        (core/options_tree.h; config/multiobject.yaml is tested against them).
#pragma once

#include "obscura/core/options_tree.h"
#include "obscura/multiobject/multi_object_tracker.h"

namespace obscura::multiobject {

void VisitOptions(OptionsVisitor& v, SensorOptions& o);
void VisitOptions(OptionsVisitor& v, SoftPriorOptions& o);
void VisitOptions(OptionsVisitor& v, DominantBufferOptions& o);
void VisitOptions(OptionsVisitor& v, RefinedInferenceOptions& o);
void VisitOptions(OptionsVisitor& v, LocalizationOptions& o);
void VisitOptions(OptionsVisitor& v, DiscoveryOptions& o);
void VisitOptions(OptionsVisitor& v, AppearanceLearningOptions& o);
void VisitOptions(OptionsVisitor& v, BlockRefinementOptions& o);
void VisitOptions(OptionsVisitor& v, MultiObjectOptions& o);

}  // namespace obscura::multiobject
