// SPDX-License-Identifier: Apache-2.0
/// @file mesh_export.h
/// @brief Iso-surface of a posterior grid (openvdb::tools::volumeToMesh) written as PLY.
///
/// Used for frames/NNNNNN/object_<k>.ply (outputs.md): the surface p = 0.5 of p_object_k, in world
/// metres, triangles counter-clockwise seen from outside (towards lower posterior; for level-set
/// grids towards higher values, OpenVDB's convention); quads are split into two triangles.
/// Written atomically.
#pragma once

#include <openvdb/openvdb.h>

#include <filesystem>
#include <vector>

namespace obscura {

struct MeshExportOptions {
  /// Iso-value of the surface (posterior), in (0, 1).
  double isovalue = 0.5;
  /// openvdb volumeToMesh adaptivity in [0, 1]; 0 = uniform (every voxel), higher = fewer faces.
  double adaptivity = 0.0;
  /// Binary little-endian PLY (true) or ASCII (false).
  bool binary = true;
  bool Check(std::string* error) const;
};

struct TriangleMesh {
  std::vector<openvdb::Vec3s> points_in_world;  // metres
  std::vector<openvdb::Vec3I> triangles;        // indices into points, counter-clockwise from outside
};

/// Extracts the iso-surface of `grid` (tiles included).
TriangleMesh ExtractIsoSurface(const openvdb::FloatGrid& grid, const MeshExportOptions& options);

/// Writes `mesh` as PLY (vertex x y z float; face list uchar int vertex_indices) atomically.
void WritePly(const std::filesystem::path& path, const TriangleMesh& mesh, bool binary);

/// ExtractIsoSurface + WritePly; returns the mesh that was written.
TriangleMesh WriteIsoSurfacePly(const std::filesystem::path& path, const openvdb::FloatGrid& grid,
                                const MeshExportOptions& options);

}  // namespace obscura
