// SPDX-License-Identifier: Apache-2.0
/// @file options_fields.h
/// @brief The fields of eval's options by key, for the options tree (core/options_tree.h;
///        config/eval.yaml is tested against them).
#pragma once

#include "obscura/core/options_tree.h"
#include "obscura/eval/evaluate.h"

namespace obscura::eval {

void VisitOptions(OptionsVisitor& v, OccluderThresholds& o);
void VisitOptions(OptionsVisitor& v, EvalOptions& o);

}  // namespace obscura::eval
