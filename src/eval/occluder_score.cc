// SPDX-License-Identifier: Apache-2.0
/// @file occluder_score.cc
/// @brief Occluder precision / recall with a one-map-voxel tolerance (see the header).
#include "obscura/eval/occluder_score.h"

#include <openvdb/tools/Morphology.h>

#include <cmath>

#include "obscura/core/error.h"
#include "obscura/eval/lattice.h"

namespace obscura::eval {
namespace {

/// Map-lattice mask of the voxels that touch the truth: centre inside a true voxel (nearest
/// resampling) or containing a true voxel's centre.
openvdb::BoolGrid::Ptr TruthOnMapLattice(const openvdb::BoolGrid& truth, double truth_h, double map_h) {
  auto truth_float = openvdb::FloatGrid::create(0.0f);
  truth_float->setTransform(openvdb::math::Transform::createLinearTransform(truth_h));
  auto mask = openvdb::BoolGrid::create(false);
  mask->setTransform(openvdb::math::Transform::createLinearTransform(map_h));
  auto acc = mask->getAccessor();
  const double map_over_truth = truth_h / map_h;
  {
    auto float_acc = truth_float->getAccessor();
    ForEachActiveVoxel(truth, truth.evalActiveVoxelBoundingBox(), [&](const openvdb::Coord& ijk, bool) {
      float_acc.setValueOn(ijk, 1.0f);
      acc.setValueOn(openvdb::Coord(SourceIndex(ijk.x(), map_over_truth), SourceIndex(ijk.y(), map_over_truth),
                                    SourceIndex(ijk.z(), map_over_truth)),
                     true);
    });
  }
  if (truth.empty()) return mask;
  // Map voxels whose centre lies inside a true voxel: nearest resampling truth -> map lattice.
  openvdb::CoordBBox map_box = truth.evalActiveVoxelBoundingBox();
  const double truth_over_map = map_h / truth_h;
  openvdb::Coord lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::floor((map_box.min()[a] - 0.5) / truth_over_map)) - 1;
    hi[a] = static_cast<int>(std::ceil((map_box.max()[a] + 0.5) / truth_over_map)) + 1;
  }
  const auto resampled = ResampleNearest(*truth_float, map_h, openvdb::CoordBBox(lo, hi));
  ForEachActiveVoxel(*resampled, resampled->evalActiveVoxelBoundingBox(),
                     [&](const openvdb::Coord& ijk, float) { acc.setValueOn(ijk, true); });
  return mask;
}

OccluderSetScore ScoreSet(const openvdb::BoolGrid& predicted, std::int64_t predicted_voxels, double map_h,
                          const openvdb::BoolGrid& truth_near, const openvdb::BoolGrid& truth,
                          const openvdb::BoolGrid& revealed, double truth_h) {
  OccluderSetScore score;
  score.predicted_voxels = predicted_voxels;
  score.predicted_m3 = predicted_voxels * map_h * map_h * map_h;
  if (predicted_voxels > 0) {
    std::int64_t correct = 0;
    auto near_acc = truth_near.getConstAccessor();
    ForEachActiveVoxel(predicted, predicted.evalActiveVoxelBoundingBox(), [&](const openvdb::Coord& ijk, bool) {
      if (near_acc.isValueOn(ijk)) ++correct;
    });
    score.precision = static_cast<double>(correct) / predicted_voxels;
  }
  // Recall: truth voxels whose map voxel is within one map voxel of a predicted voxel.
  openvdb::BoolGrid::Ptr predicted_near = predicted.deepCopy();
  openvdb::tools::dilateActiveValues(predicted_near->tree(), 1, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                     openvdb::tools::EXPAND_TILES);
  auto pred_acc = predicted_near->getConstAccessor();
  const double map_over_truth = truth_h / map_h;
  auto recall_of = [&](const openvdb::BoolGrid& set) -> std::optional<double> {
    std::int64_t total = 0, hit = 0;
    ForEachActiveVoxel(set, set.evalActiveVoxelBoundingBox(), [&](const openvdb::Coord& ijk, bool) {
      ++total;
      const openvdb::Coord m(SourceIndex(ijk.x(), map_over_truth), SourceIndex(ijk.y(), map_over_truth),
                             SourceIndex(ijk.z(), map_over_truth));
      if (pred_acc.isValueOn(m)) ++hit;
    });
    if (total == 0) return std::nullopt;
    return static_cast<double>(hit) / total;
  };
  score.recall = recall_of(revealed);
  score.recall_all = recall_of(truth);
  return score;
}

std::int64_t CountVoxels(const openvdb::BoolGrid& mask) { return static_cast<std::int64_t>(mask.activeVoxelCount()); }

}  // namespace

openvdb::BoolGrid::Ptr TruthWithinOneMapVoxel(const openvdb::BoolGrid& true_occluder, double truth_voxel_size_m,
                                              double map_voxel_size_m) {
  openvdb::BoolGrid::Ptr near = TruthOnMapLattice(true_occluder, truth_voxel_size_m, map_voxel_size_m);
  openvdb::tools::dilateActiveValues(near->tree(), 1, openvdb::tools::NN_FACE_EDGE_VERTEX,
                                     openvdb::tools::EXPAND_TILES);
  return near;
}

OccluderScore ScoreOccluder(const openvdb::FloatGrid& p_occluder, const openvdb::FloatGrid& reliability,
                            const openvdb::BoolGrid& true_occluder, const openvdb::BoolGrid& revealed,
                            double truth_voxel_size_m, const VolumeSpec& volume,
                            const OccluderThresholds& thresholds) {
  OccluderScore score;
  const double map_h = LatticeVoxelSize(p_occluder, "occluder map");
  const double rel_h = LatticeVoxelSize(reliability, "occluder map");
  if (!SameVoxelSize(map_h, rel_h))
    throw InputError("occluder map: grids 'p_occluder' (voxel " + std::to_string(map_h) + " m) and 'reliability' (" +
                     std::to_string(rel_h) + " m) must share one lattice");
  score.map_voxel_size_m = map_h;
  score.truth_voxel_size_m = truth_voxel_size_m;
  const double truth_voxel_m3 = std::pow(truth_voxel_size_m, 3);
  score.truth_voxels = CountVoxels(true_occluder);
  score.revealed_voxels = CountVoxels(revealed);
  score.truth_m3 = score.truth_voxels * truth_voxel_m3;
  score.revealed_m3 = score.revealed_voxels * truth_voxel_m3;
  if (p_occluder.background() > thresholds.p_occluder)
    score.warnings.push_back("occluder map: background p_occluder " + std::to_string(p_occluder.background()) +
                             " is above the threshold; only active voxels are scored");

  // Predicted sets on the map lattice, inside the volume.
  const openvdb::CoordBBox box = VolumeIndexBox(volume, map_h);
  auto raw = openvdb::BoolGrid::create(false), reliable = openvdb::BoolGrid::create(false);
  raw->setTransform(openvdb::math::Transform::createLinearTransform(map_h));
  reliable->setTransform(openvdb::math::Transform::createLinearTransform(map_h));
  std::int64_t raw_count = 0, reliable_count = 0;
  {
    auto raw_acc = raw->getAccessor();
    auto reliable_acc = reliable->getAccessor();
    auto rel_acc = reliability.getConstAccessor();
    ForEachActiveVoxel(p_occluder, box, [&](const openvdb::Coord& ijk, float p) {
      if (!(p > thresholds.p_occluder)) return;
      raw_acc.setValueOn(ijk, true);
      ++raw_count;
      if (rel_acc.getValue(ijk) > thresholds.reliability) {
        reliable_acc.setValueOn(ijk, true);
        ++reliable_count;
      }
    });
  }
  // Truth within one map voxel: touch-set on the map lattice, dilated by its 26 neighbours.
  openvdb::BoolGrid::Ptr truth_near = TruthWithinOneMapVoxel(true_occluder, truth_voxel_size_m, map_h);
  score.raw = ScoreSet(*raw, raw_count, map_h, *truth_near, true_occluder, revealed, truth_voxel_size_m);
  score.reliable = ScoreSet(*reliable, reliable_count, map_h, *truth_near, true_occluder, revealed, truth_voxel_size_m);
  return score;
}

}  // namespace obscura::eval
