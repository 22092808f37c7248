// SPDX-License-Identifier: Apache-2.0
/// @file fuzz_input.h
/// @brief Shared by the libFuzzer targets: each input is written to a file (the loaders take
///        paths) in a per-process folder; a loader may throw InputError (the documented failure,
///        exit 3) and nothing else: any other exception escapes and libFuzzer reports it.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace obscura::fuzz {

/// A per-process scratch folder (removed at exit by the OS's /tmp cleaning; small).
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = std::filesystem::temp_directory_path() / ("obscura_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes the fuzzer's bytes to `name` in the scratch folder; returns its path.
inline std::filesystem::path WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path p = ScratchDir() / name;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

}  // namespace obscura::fuzz
