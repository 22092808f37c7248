// SPDX-License-Identifier: Apache-2.0
/// @file scene_fuzzer.cc
/// @brief libFuzzer target: LoadScene on a fuzzed scene.yaml next to a valid tiny dataset (so the
///        input reaches every key's parser, the frame patterns and the first-frame checks).
#include "core/test_dataset.h"
#include "fuzz_input.h"
#include "obscura/core/error.h"
#include "obscura/core/scene.h"

namespace {
std::filesystem::path DatasetDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = obscura::fuzz::ScratchDir() / "dataset";
    obscura::testing::WriteTinyDataset(d);
    return d;
  }();
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path dir = DatasetDir();
  std::ofstream(dir / "scene.yaml", std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    obscura::LoadScene(dir / "scene.yaml");
  } catch (const obscura::InputError&) {
  }
  return 0;
}
