// SPDX-License-Identifier: Apache-2.0
/// @file test_dir.h
/// @brief The appearance tests' temporary folder: the suite-wide helper (tests/common/temp_dir.h).
#pragma once

#include "common/temp_dir.h"
