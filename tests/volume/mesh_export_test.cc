// SPDX-License-Identifier: Apache-2.0
/// @file mesh_export_test.cc
/// @brief Iso-surface PLY of an analytic sphere posterior (voxels near the rim, a tile inside):
///        bounding box, outward orientation and enclosed volume; binary and ASCII files read back.
#include "obscura/volume/mesh_export.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace obscura {
namespace {

namespace fs = std::filesystem;

// p = clamp(0.5 + (r - |x - c|) / voxel, 0, 1): the 0.5 iso-surface is the sphere |x - c| = r.
openvdb::FloatGrid::Ptr SphereGrid(const openvdb::Vec3d& c, double r, double voxel) {
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
  auto acc = grid->getAccessor();
  const int n = static_cast<int>(std::ceil((r + 2 * voxel) / voxel)) + 1;
  const openvdb::Coord ci(static_cast<int>(std::lround(c.x() / voxel)), static_cast<int>(std::lround(c.y() / voxel)),
                          static_cast<int>(std::lround(c.z() / voxel)));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k) {
        const openvdb::Coord ijk = ci + openvdb::Coord(i, j, k);
        const double d = (grid->transform().indexToWorld(ijk) - c).length();
        const double p = std::clamp(0.5 + (r - d) / voxel, 0.0, 1.0);
        if (p > 0) acc.setValue(ijk, static_cast<float>(p));
      }
  // Replace the interior by a tile (p = 1), as the sparse hull does.
  // The leaf holding the centre: every voxel of it is within 7 sqrt(3) < r / voxel - 0.5 of it.
  const openvdb::Coord lo(ci.x() & ~7, ci.y() & ~7, ci.z() & ~7);
  grid->tree().fill(openvdb::CoordBBox(lo, lo.offsetBy(7)), 1.0f, true);
  return grid;
}

// Signed volume by the divergence theorem: positive iff the triangles face outwards.
double SignedVolume(const std::vector<openvdb::Vec3s>& p, const std::vector<openvdb::Vec3I>& t) {
  double v = 0;
  for (const auto& f : t) v += p[f[0]].dot(p[f[1]].cross(p[f[2]])) / 6.0;
  return v;
}

struct PlyData {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
};

PlyData ReadPly(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line, format;
  size_t nv = 0, nf = 0;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ls(line);
    std::string a, b;
    ls >> a >> b;
    if (a == "format") format = b;
    if (a == "element" && b == "vertex") ls >> nv;
    if (a == "element" && b == "face") ls >> nf;
  }
  PlyData d;
  d.points.resize(nv);
  d.triangles.resize(nf);
  if (format == "binary_little_endian") {
    for (auto& p : d.points) in.read(reinterpret_cast<char*>(p.asPointer()), 12);
    for (auto& t : d.triangles) {
      uint8_t n;
      int32_t idx[3];
      in.read(reinterpret_cast<char*>(&n), 1);
      in.read(reinterpret_cast<char*>(idx), 12);
      EXPECT_EQ(n, 3);
      t = openvdb::Vec3I(idx[0], idx[1], idx[2]);
    }
  } else {
    for (auto& p : d.points) in >> p[0] >> p[1] >> p[2];
    for (auto& t : d.triangles) {
      int n;
      in >> n >> t[0] >> t[1] >> t[2];
      EXPECT_EQ(n, 3);
    }
  }
  EXPECT_TRUE(static_cast<bool>(in)) << path;
  return d;
}

TEST(MeshExport, SphereIsoSurfaceHasTheSpheresBoundingBoxAndVolume) {
  const double voxel = 0.02, r = 0.3;
  const openvdb::Vec3d c(0.5, -0.2, 1.0);
  const auto grid = SphereGrid(c, r, voxel);
  ASSERT_GT(grid->tree().activeTileCount(), 0u);
  const fs::path dir = fs::temp_directory_path() / ("obscura_mesh_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  for (const bool binary : {true, false}) {
    MeshExportOptions options;
    options.binary = binary;
    const fs::path path = dir / (binary ? "object_1.ply" : "object_1_ascii.ply");
    const TriangleMesh mesh = WriteIsoSurfacePly(path, *grid, options);
    const PlyData ply = ReadPly(path);
    ASSERT_EQ(ply.points.size(), mesh.points_in_world.size());
    ASSERT_EQ(ply.triangles.size(), mesh.triangles.size());
    ASSERT_GT(ply.triangles.size(), 1000u);
    openvdb::Vec3s lo(1e9f), hi(-1e9f);
    for (const auto& p : ply.points) {
      lo = openvdb::math::minComponent(lo, p);
      hi = openvdb::math::maxComponent(hi, p);
    }
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(lo[a], c[a] - r, 0.5 * voxel) << "axis " << a;
      EXPECT_NEAR(hi[a], c[a] + r, 0.5 * voxel) << "axis " << a;
    }
    const double v = SignedVolume(ply.points, ply.triangles);
    EXPECT_NEAR(v, 4.0 / 3.0 * M_PI * r * r * r, 0.03 * 4.0 / 3.0 * M_PI * r * r * r);  // positive: outwards
  }
  fs::remove_all(dir);
}

TEST(MeshExport, RejectsIsovalueOutsideTheUnitInterval) {
  MeshExportOptions options;
  options.isovalue = 1.5;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_ANY_THROW(ExtractIsoSurface(*openvdb::FloatGrid::create(0.0f), options));
}

}  // namespace
}  // namespace obscura
