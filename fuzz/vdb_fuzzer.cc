// SPDX-License-Identifier: Apache-2.0
/// @file vdb_fuzzer.cc
/// @brief libFuzzer target: the VDB result reader eval uses (ReadFloatGrid of dynamic.vdb's
///        p_object_1 and of the ground truth's occupancy), and ReadDynamicVdb.
#include "fuzz_input.h"
#include "obscura/core/error.h"
#include "obscura/eval/lattice.h"
#include "obscura/volume/dynamic_vdb.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path file = obscura::fuzz::WriteInput("dynamic.vdb", data, size);
  try {
    obscura::ReadFloatGrid(file, "p_object_1");
  } catch (const obscura::InputError&) {
  }
  try {
    obscura::ReadDynamicVdb(file);
  } catch (const obscura::InputError&) {
  }
  return 0;
}
