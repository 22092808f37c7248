// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.h
/// @brief The fields of `obscura reconstruct`'s options by key: the options tree of run.json
///        "parameters", of `reconstruct --config FILE.yaml` and of config/reconstruct.yaml
///        (core/options_tree.h). The module structs are sections with their modules' fields.
#pragma once

#include "obscura/core/options_tree.h"
#include "obscura/pipeline/reconstruct.h"

namespace obscura {

void VisitOptions(OptionsVisitor& v, ReconstructOccluderOptions& o);
/// enabled, label_threshold, then MultiObjectOptions' fields at the same level (`store` is not a
/// field: the run sets it from ReconstructOptions::appearance).
void VisitOptions(OptionsVisitor& v, MultiObjectStageOptions& o);
void VisitOptions(OptionsVisitor& v, ReconstructOptions& o);

/// Reads an options file with the keys of config/reconstruct.yaml into *options (keys it does not
/// name keep their values). Throws InputError naming the file and key on an unknown key or a
/// value of the wrong type; ranges are left to ReconstructOptions::Check.
void LoadReconstructOptions(const std::filesystem::path& file, ReconstructOptions* options);

}  // namespace obscura
