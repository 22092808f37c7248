// SPDX-License-Identifier: Apache-2.0
/// @file calibration_fuzzer.cc
/// @brief libFuzzer target: every calibration reader (OpenCV YAML, Middlebury par, COLMAP text,
///        projection matrices). The first byte picks the reader, the rest is the file.
#include "fuzz_input.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int reader = data[0] % 4;
  ++data;
  --size;
  try {
    switch (reader) {
      case 0:
        obscura::ReadCamerasOpenCv(obscura::fuzz::WriteInput("cameras.yaml", data, size));
        break;
      case 1:
        obscura::ReadMiddleburyPar(obscura::fuzz::WriteInput("cams_par.txt", data, size), 64, 48);
        break;
      case 2: {
        // COLMAP: cameras.txt and images.txt in one folder, split at the first 0 byte.
        size_t cut = 0;
        while (cut < size && data[cut] != 0) ++cut;
        obscura::fuzz::WriteInput("colmap/cameras.txt", data, cut);
        const std::filesystem::path images =
            obscura::fuzz::WriteInput("colmap/images.txt", data + std::min(size, cut + 1), size - std::min(size, cut + 1));
        obscura::ReadColmapText(images.parent_path());
        break;
      }
      default:
        obscura::ReadProjectionMatrices(obscura::fuzz::WriteInput("cams.P", data, size));
    }
  } catch (const obscura::InputError&) {
  }
  return 0;
}
