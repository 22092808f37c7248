// SPDX-License-Identifier: Apache-2.0
/// @file mesh_export.cc
/// @brief volumeToMesh + PLY writer (see mesh_export.h). The only translation unit that includes
///        the heavy VolumeToMesh header.
#include "obscura/volume/mesh_export.h"

#include <openvdb/tools/VolumeToMesh.h>

#include <cstdint>
#include <utility>
#include <fstream>
#include <stdexcept>
#include <string>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/core/options_error.h"

namespace obscura {

bool MeshExportOptions::Check(std::string* error) const {
  if (!(isovalue > 0 && isovalue < 1)) {
    *error = "isovalue must be in (0, 1), got " + std::to_string(isovalue);
    return false;
  }
  if (!(adaptivity >= 0 && adaptivity <= 1)) {
    *error = "adaptivity must be in [0, 1], got " + std::to_string(adaptivity);
    return false;
  }
  return true;
}

TriangleMesh ExtractIsoSurface(const openvdb::FloatGrid& grid, const MeshExportOptions& options) {
  CheckOptions(options, "mesh options");
  TriangleMesh mesh;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, mesh.points_in_world, mesh.triangles, quads, options.isovalue,
                               options.adaptivity);
  mesh.triangles.reserve(mesh.triangles.size() + 2 * quads.size());
  for (const openvdb::Vec4I& q : quads) {
    mesh.triangles.emplace_back(q[0], q[1], q[2]);
    mesh.triangles.emplace_back(q[0], q[2], q[3]);
  }
  // For non-level-set grids volumeToMesh's polygons face the higher values (measured by the signed
  // volume in mesh_export_test.cc); a posterior is high inside, so flip them to face outwards.
  if (grid.getGridClass() != openvdb::GRID_LEVEL_SET)
    for (openvdb::Vec3I& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

void WritePly(const std::filesystem::path& path, const TriangleMesh& mesh, bool binary) {
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error("cannot open " + tmp.string() + " for writing");
    out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
        << "comment obscura iso-surface, world metres\n"
        << "element vertex " << mesh.points_in_world.size() << "\n"
        << "property float x\nproperty float y\nproperty float z\n"
        << "element face " << mesh.triangles.size() << "\n"
        << "property list uchar int vertex_indices\nend_header\n";
    if (binary) {
      static_assert(sizeof(float) == 4 && sizeof(int32_t) == 4);
      for (const openvdb::Vec3s& p : mesh.points_in_world) out.write(reinterpret_cast<const char*>(p.asPointer()), 12);
      for (const openvdb::Vec3I& t : mesh.triangles) {
        const uint8_t n = 3;
        const int32_t idx[3] = {static_cast<int32_t>(t[0]), static_cast<int32_t>(t[1]), static_cast<int32_t>(t[2])};
        out.write(reinterpret_cast<const char*>(&n), 1);
        out.write(reinterpret_cast<const char*>(idx), 12);
      }
    } else {
      out.precision(9);
      for (const openvdb::Vec3s& p : mesh.points_in_world) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
      for (const openvdb::Vec3I& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    }
    out.close();
    if (!out) throw std::runtime_error("failed writing " + tmp.string());
  });
}

TriangleMesh WriteIsoSurfacePly(const std::filesystem::path& path, const openvdb::FloatGrid& grid,
                                const MeshExportOptions& options) {
  TriangleMesh mesh = ExtractIsoSurface(grid, options);
  WritePly(path, mesh, options.binary);
  return mesh;
}

}  // namespace obscura
