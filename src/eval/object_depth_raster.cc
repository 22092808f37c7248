// SPDX-License-Identifier: Apache-2.0
/// @file object_depth_raster.cc
/// @brief Per-camera normalised-coordinate raster of the objects' largest depth (see the header).
#include "obscura/eval/object_depth_raster.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>


namespace obscura::eval {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Slack, in normalised coordinates and relative depth, for the rounding of the two computations
/// (this one and the ray march's). It only makes the bound looser.
constexpr double kSlack = 1e-7;

struct CubeRect {
  double u_min, u_max, v_min, v_max, z_max;
};

}  // namespace

ObjectDepthRaster::ObjectDepthRaster(const Camera& camera, const openvdb::BoolGrid& objects, double voxel_size_m,
                                     int max_cells_per_axis)
    : camera_(camera) {
  // One box per leaf node (the bounding box of its active voxels) and per active tile: the box
  // contains the leaf's voxel cubes, so its rectangle and depth bound theirs (looser, far fewer).
  std::vector<CubeRect> rects;
  const double h = voxel_size_m;
  bool behind_camera = false;
  auto add_box = [&](const openvdb::CoordBBox& box) {
    CubeRect r{kInf, -kInf, kInf, -kInf, 0};
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p(((corner & 1) ? box.max().x() + 0.5 : box.min().x() - 0.5) * h,
                              ((corner & 2) ? box.max().y() + 0.5 : box.min().y() - 0.5) * h,
                              ((corner & 4) ? box.max().z() + 0.5 : box.min().z() - 0.5) * h);
      const Eigen::Vector3d q = camera.PointInCamera(p);
      if (!(q.z() > Camera::kMinDepthM)) {
        behind_camera = true;
        return;
      }
      const double u = q.x() / q.z(), v = q.y() / q.z();
      r.u_min = std::min(r.u_min, u);
      r.u_max = std::max(r.u_max, u);
      r.v_min = std::min(r.v_min, v);
      r.v_max = std::max(r.v_max, v);
      r.z_max = std::max(r.z_max, q.z());
    }
    rects.push_back(r);
  };
  for (auto leaf = objects.tree().cbeginLeaf(); leaf && !behind_camera; ++leaf) {
    openvdb::CoordBBox box;
    leaf->evalActiveBoundingBox(box, /*visitVoxels=*/true);
    if (!box.empty()) add_box(box);
  }
  auto tile = objects.cbeginValueOn();
  tile.setMaxDepth(openvdb::BoolGrid::ValueOnCIter::LEAF_DEPTH - 1);  // tiles only: leaves are done above
  for (; tile && !behind_camera; ++tile) add_box(tile.getBoundingBox());
  if (behind_camera) return;  // unbounded: every answer +infinity
  bounded_ = true;
  if (rects.empty()) return;  // empty: every answer 0
  empty_ = false;
  double u_min = kInf, u_max = -kInf, v_min = kInf, v_max = -kInf;
  for (const CubeRect& r : rects) {
    u_min = std::min(u_min, r.u_min), u_max = std::max(u_max, r.u_max);
    v_min = std::min(v_min, r.v_min), v_max = std::max(v_max, r.v_max);
  }
  u0_ = u_min - kSlack;
  v0_ = v_min - kSlack;
  cells_u_ = cells_v_ = std::max(1, max_cells_per_axis);
  cell_u_ = (u_max - u_min + 2 * kSlack) / cells_u_;
  cell_v_ = (v_max - v_min + 2 * kSlack) / cells_v_;
  max_depth_m_.assign(static_cast<size_t>(cells_u_) * cells_v_, 0.0f);
  auto cell_of = [](double x, double x0, double cell, int cells) {
    return std::clamp(static_cast<int>(std::floor((x - x0) / cell)), 0, cells - 1);
  };
  for (const CubeRect& r : rects) {
    const int iu0 = cell_of(r.u_min - kSlack, u0_, cell_u_, cells_u_), iu1 = cell_of(r.u_max + kSlack, u0_, cell_u_, cells_u_);
    const int iv0 = cell_of(r.v_min - kSlack, v0_, cell_v_, cells_v_), iv1 = cell_of(r.v_max + kSlack, v0_, cell_v_, cells_v_);
    // Rounded up to float, so the stored depth is never below the cube's.
    const float z = std::nextafter(static_cast<float>(r.z_max), std::numeric_limits<float>::max());
    for (int iv = iv0; iv <= iv1; ++iv)
      for (int iu = iu0; iu <= iu1; ++iu) {
        float& cell = max_depth_m_[static_cast<size_t>(iv) * cells_u_ + iu];
        cell = std::max(cell, z);
      }
  }
}

double ObjectDepthRaster::MaxRayParameter(const Eigen::Vector3d& point_in_world) const {
  if (!bounded_) return kInf;
  if (empty_) return 0;
  const Eigen::Vector3d q = camera_.PointInCamera(point_in_world);
  if (!(q.z() > Camera::kMinDepthM)) return kInf;
  const double u = q.x() / q.z(), v = q.y() / q.z();
  const double fu = std::floor((u - u0_) / cell_u_), fv = std::floor((v - v0_) / cell_v_);
  if (fu < 0 || fv < 0 || fu >= cells_u_ || fv >= cells_v_) return 0;  // outside every cube's rectangle
  const float z_max = max_depth_m_[static_cast<size_t>(fv) * cells_u_ + static_cast<size_t>(fu)];
  if (z_max == 0.0f) return 0;
  return static_cast<double>(z_max) / q.z() * (1 + kSlack) + kSlack;
}

std::vector<ObjectDepthRaster> BuildObjectDepthRasters(const std::vector<Camera>& cameras,
                                                       const openvdb::BoolGrid& objects, double voxel_size_m) {
  std::vector<std::unique_ptr<ObjectDepthRaster>> built(cameras.size());
  tbb::parallel_for(size_t{0}, cameras.size(), [&](size_t c) {
    built[c] = std::make_unique<ObjectDepthRaster>(cameras[c], objects, voxel_size_m);
  });
  std::vector<ObjectDepthRaster> rasters;
  rasters.reserve(cameras.size());
  for (auto& r : built) rasters.push_back(std::move(*r));
  return rasters;
}

}  // namespace obscura::eval
