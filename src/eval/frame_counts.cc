// SPDX-License-Identifier: Apache-2.0
/// @file frame_counts.cc
/// @brief Per-frame overlap counting and the ghost test by a Euclidean ball stencil.
///
/// Ghost test: for a predicted voxel with no true object at its own position, the ball of radius
/// ghost_distance_m around it is searched for a true object voxel, offsets sorted by distance so
/// that voxels near the truth exit early. Leaf nodes of `truth` that the ball's bounding box
/// touches are checked first: if none exists (and no active tile), the voxel is a ghost at once.
#include "obscura/eval/frame_counts.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "obscura/eval/lattice.h"

namespace obscura::eval {
namespace {

int LabelOf(float value) { return static_cast<int>(std::lround(value)); }

/// Offsets d with |d| * voxel_size <= radius, nearest first.
std::vector<openvdb::Coord> BallStencil(double radius_voxels) {
  const int r = static_cast<int>(std::floor(radius_voxels + 1e-9));
  const double r2 = radius_voxels * radius_voxels * (1 + 1e-9);
  std::vector<std::pair<int, openvdb::Coord>> offsets;
  for (int i = -r; i <= r; ++i)
    for (int j = -r; j <= r; ++j)
      for (int k = -r; k <= r; ++k) {
        const int d2 = i * i + j * j + k * k;
        if (d2 <= r2) offsets.push_back({d2, openvdb::Coord(i, j, k)});
      }
  std::stable_sort(offsets.begin(), offsets.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<openvdb::Coord> result;
  for (const auto& o : offsets) result.push_back(o.second);
  return result;
}

bool IsTrueObject(const openvdb::FloatGrid::ConstAccessor& truth, const openvdb::CoordBBox& box,
                  const openvdb::Coord& ijk) {
  if (!box.isInside(ijk)) return false;
  float value = 0;
  return truth.probeValue(ijk, value) && LabelOf(value) > 0;
}

/// False if no leaf node or active tile of `truth` intersects `region`: nothing can be there.
bool MayHoldTruth(const openvdb::FloatGrid::ConstAccessor& truth, const openvdb::CoordBBox& region) {
  constexpr int kLeafDim = openvdb::FloatTree::LeafNodeType::DIM;
  const openvdb::Coord lo = region.min() & ~(kLeafDim - 1), hi = region.max() & ~(kLeafDim - 1);
  for (int i = lo.x(); i <= hi.x(); i += kLeafDim)
    for (int j = lo.y(); j <= hi.y(); j += kLeafDim)
      for (int k = lo.z(); k <= hi.z(); k += kLeafDim) {
        const openvdb::Coord origin(i, j, k);
        if (truth.probeConstLeaf(origin) != nullptr || truth.isValueOn(origin)) return true;
      }
  return false;
}

}  // namespace

std::int64_t FrameCounts::TrueForeground() const {
  std::int64_t n = 0;
  for (const auto& [label, count] : true_voxels) n += count;
  return n;
}

std::int64_t FrameCounts::PredictedForeground() const {
  std::int64_t n = 0;
  for (const auto& [label, count] : predicted_voxels) n += count;
  return n;
}

std::int64_t FrameCounts::ForegroundIntersection() const {
  std::int64_t n = 0;
  for (const auto& [pair, count] : overlap)
    if (pair.second > 0) n += count;
  return n;
}

FrameCounts CountFrame(const openvdb::FloatGrid& truth, const openvdb::FloatGrid& predicted,
                       const openvdb::CoordBBox& box, double voxel_size_m, double ghost_distance_m) {
  FrameCounts counts;
  ForEachActiveVoxel(truth, box, [&](const openvdb::Coord& ijk, float value) {
    const int t = LabelOf(value);
    if (t <= 0) return;
    ++counts.true_voxels[t];
    counts.true_index_sum.try_emplace(t, 0.0, 0.0, 0.0).first->second += ijk.asVec3d();
  });

  const double radius_voxels = ghost_distance_m / voxel_size_m;
  const std::vector<openvdb::Coord> stencil = BallStencil(radius_voxels);
  const int reach = static_cast<int>(std::floor(radius_voxels + 1e-9));
  openvdb::FloatGrid::ConstAccessor truth_acc = truth.getConstAccessor();
  ForEachActiveVoxel(predicted, box, [&](const openvdb::Coord& ijk, float value) {
    const int p = LabelOf(value);
    if (p == 0) return;
    ++counts.predicted_voxels[p];
    float truth_value = 0;
    const int t = truth_acc.probeValue(ijk, truth_value) ? std::max(0, LabelOf(truth_value)) : 0;
    ++counts.overlap[{p, t}];
    if (t > 0) return;
    // Ghost: no true object voxel within ghost_distance_m (Euclidean, centre to centre).
    const openvdb::CoordBBox ball(ijk.offsetBy(-reach), ijk.offsetBy(reach));
    bool near_truth = false;
    if (MayHoldTruth(truth_acc, ball)) {
      for (const openvdb::Coord& d : stencil)
        if (IsTrueObject(truth_acc, box, ijk + d)) {
          near_truth = true;
          break;
        }
    }
    if (!near_truth) ++counts.ghost_voxels;
  });
  return counts;
}

openvdb::BoolGrid::Ptr TrueForegroundMask(const openvdb::FloatGrid& truth, const openvdb::CoordBBox& box) {
  auto mask = openvdb::BoolGrid::create(false);
  mask->setTransform(truth.transform().copy());
  auto acc = mask->getAccessor();
  ForEachActiveVoxel(truth, box, [&](const openvdb::Coord& ijk, float value) {
    if (LabelOf(value) > 0) acc.setValueOn(ijk, true);
  });
  return mask;
}

}  // namespace obscura::eval
