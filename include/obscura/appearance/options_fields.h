// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.h
/// @brief The fields of the appearance options structs by key, for the options tree
///        (core/options_tree.h; config/appearance.yaml is tested against them).
#pragma once

#include "obscura/appearance/appearance_store.h"
#include "obscura/appearance/foreground_evidence.h"
#include "obscura/core/options_tree.h"

namespace obscura {

void VisitOptions(OptionsVisitor& v, SilhouetteSensorOptions& o);
void VisitOptions(OptionsVisitor& v, ColorCompensationOptions& o);
void VisitOptions(OptionsVisitor& v, ShadowModelOptions& o);
void VisitOptions(OptionsVisitor& v, ViewMissEstimationOptions& o);
void VisitOptions(OptionsVisitor& v, ForegroundEvidenceOptions& o);
void VisitOptions(OptionsVisitor& v, BackgroundModelOptions& o);
void VisitOptions(OptionsVisitor& v, ColorGmmOptions& o);
void VisitOptions(OptionsVisitor& v, AppearanceStoreOptions& o);

}  // namespace obscura
