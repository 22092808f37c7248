// SPDX-License-Identifier: Apache-2.0
/// @file checkpoint_fuzzer.cc
/// @brief libFuzzer target: ReadCheckpoint on a fuzzed checkpoint/checkpoint.json.
#include "fuzz_input.h"
#include "obscura/core/error.h"
#include "pipeline/checkpoint.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path file = obscura::fuzz::WriteInput("checkpoint/checkpoint.json", data, size);
  try {
    obscura::pipeline_internal::ReadCheckpoint(file.parent_path());
  } catch (const obscura::InputError&) {
  }
  return 0;
}
