// SPDX-License-Identifier: Apache-2.0
/// @file vdb_header.h
/// @brief Header-only check of an OpenVDB file's magic number and format version, before OpenVDB
///        opens it: OpenVDB logs a bad version to stdout (breaking "nothing on stdout for bad
///        input", docs/cli.md) and trusts the rest of the header.
#pragma once

#include <openvdb/version.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace obscura {

/// Empty if `file` starts like an OpenVDB file this build reads; else what is wrong.
inline std::string VdbHeaderProblem(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  int64_t magic = 0;
  uint32_t version = 0;
  in.read(reinterpret_cast<char*>(&magic), sizeof(magic));
  in.read(reinterpret_cast<char*>(&version), sizeof(version));
  if (!in) return "not an OpenVDB file (shorter than its header)";
  if (magic != openvdb::OPENVDB_MAGIC) return "not an OpenVDB file (wrong magic number)";
  if (version < openvdb::OPENVDB_FILE_VERSION_ROOTNODE_MAP || version > openvdb::OPENVDB_FILE_VERSION)
    return "unsupported OpenVDB file format version " + std::to_string(version) + " (this build reads " +
           std::to_string(openvdb::OPENVDB_FILE_VERSION_ROOTNODE_MAP) + " ... " +
           std::to_string(openvdb::OPENVDB_FILE_VERSION) + ")";
  return "";
}

}  // namespace obscura
