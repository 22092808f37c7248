// SPDX-License-Identifier: Apache-2.0
/// @file occluder_map_fuzzer.cc
/// @brief libFuzzer target: OccluderMap::Load (the .ot loader: OctoMap header, Obscura metadata
///        and provenance blocks, node stream), then a walk over the loaded map.
#include "fuzz_input.h"
#include "obscura/core/error.h"
#include "obscura/occluder/occluder_map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const obscura::OccluderMap map = obscura::OccluderMap::Load(obscura::fuzz::WriteInput("map.ot", data, size));
    map.Info();
  } catch (const obscura::InputError&) {
  }
  return 0;
}
