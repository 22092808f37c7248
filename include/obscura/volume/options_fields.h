// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.h
/// @brief The fields of the volume options structs by key, for the options tree
///        (core/options_tree.h; config/volume.yaml is tested against them).
#pragma once

#include "obscura/core/options_tree.h"
#include "obscura/volume/mesh_export.h"
#include "obscura/volume/probabilistic_hull.h"

namespace obscura {

void VisitOptions(OptionsVisitor& v, HullOptions& o);
void VisitOptions(OptionsVisitor& v, MeshExportOptions& o);

}  // namespace obscura
