// SPDX-License-Identifier: Apache-2.0
/// @file occluder_concavity.cc
/// @brief Free space inside the true occluders' bounding boxes, scored against the map (see header).
#include "obscura/eval/occluder_concavity.h"

#include <algorithm>
#include <deque>

#include "obscura/eval/lattice.h"
#include "obscura/eval/revealed_occluder.h"

namespace obscura::eval {

std::vector<std::vector<openvdb::Coord>> ConnectedComponents(const openvdb::BoolGrid& mask) {
  std::vector<openvdb::Coord> voxels;
  ForEachActiveVoxel(mask, mask.evalActiveVoxelBoundingBox(), [&](const openvdb::Coord& ijk, bool) { voxels.push_back(ijk); });
  std::sort(voxels.begin(), voxels.end(), [](const openvdb::Coord& a, const openvdb::Coord& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() != b.y() ? a.y() < b.y() : a.z() < b.z();
  });
  openvdb::BoolGrid seen(false);
  auto seen_acc = seen.getAccessor();
  auto mask_acc = mask.getConstAccessor();
  std::vector<std::vector<openvdb::Coord>> components;
  for (const openvdb::Coord& seed : voxels) {
    if (seen_acc.isValueOn(seed)) continue;
    std::vector<openvdb::Coord> component;
    std::deque<openvdb::Coord> queue{seed};
    seen_acc.setValueOn(seed, true);
    while (!queue.empty()) {
      const openvdb::Coord c = queue.front();
      queue.pop_front();
      component.push_back(c);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const openvdb::Coord n = c.offsetBy(dx, dy, dz);
            if (!mask_acc.isValueOn(n) || seen_acc.isValueOn(n)) continue;
            seen_acc.setValueOn(n, true);
            queue.push_back(n);
          }
    }
    components.push_back(std::move(component));
  }
  return components;
}

namespace {

std::optional<double> Fraction(std::int64_t part, std::int64_t whole) {
  if (whole == 0) return std::nullopt;
  return static_cast<double>(part) / static_cast<double>(whole);
}

void FinishFractions(ConcavityCounts* c) {
  c->raw_occluder_fraction = Fraction(c->raw_occluder, c->scored_voxels);
  c->reliable_occluder_fraction = Fraction(c->reliable_occluder, c->scored_voxels);
  c->observed_free_fraction = Fraction(c->observed_free, c->scored_voxels);
}

}  // namespace

ConcavityScore ScoreOccluderConcavities(const openvdb::FloatGrid& p_occluder, const openvdb::FloatGrid& reliability,
                                        const openvdb::BoolGrid& true_occluder, double truth_voxel_size_m,
                                        const openvdb::BoolGrid& objects_union, const std::vector<Camera>& cameras,
                                        const VolumeSpec& volume, const OccluderThresholds& thresholds,
                                        bool threaded) {
  ConcavityScore score;
  const double h_t = truth_voxel_size_m;
  score.truth_voxel_size_m = h_t;
  const double h_m = LatticeVoxelSize(p_occluder, "occluder map");
  const double h_u = objects_union.voxelSize()[0];
  const openvdb::CoordBBox volume_box = VolumeIndexBox(volume, h_t);

  // Components and their concavities (bounding box minus occluder, inside the volume).
  auto truth_acc = true_occluder.getConstAccessor();
  auto concavity = openvdb::BoolGrid::create(false);
  concavity->setTransform(openvdb::math::Transform::createLinearTransform(h_t));
  std::vector<openvdb::CoordBBox> boxes;
  for (const auto& voxels : ConnectedComponents(true_occluder)) {
    openvdb::CoordBBox box;
    for (const openvdb::Coord& c : voxels) box.expand(c);
    ConcavityComponent component;
    component.occluder_voxels = static_cast<std::int64_t>(voxels.size());
    for (int a = 0; a < 3; ++a) {
      component.min_world_m[a] = (box.min()[a] - 0.5) * h_t;
      component.max_world_m[a] = (box.max()[a] + 0.5) * h_t;
    }
    box.intersect(volume_box);
    auto acc = concavity->getAccessor();
    for (int i = box.min().x(); i <= box.max().x(); ++i)
      for (int j = box.min().y(); j <= box.max().y(); ++j)
        for (int k = box.min().z(); k <= box.max().z(); ++k) {
          const openvdb::Coord ijk(i, j, k);
          if (truth_acc.isValueOn(ijk)) continue;
          acc.setValueOn(ijk, true);
          ++component.counts.concavity_voxels;
        }
    boxes.push_back(box);
    score.components.push_back(component);
  }

  // Revealed: a camera sees a true object through the voxel, past no true occluder (revealed_occluder.h),
  // or a true object occupied the voxel.
  openvdb::BoolGrid::Ptr revealed = ComputeRevealedFree(*concavity, h_t, objects_union, true_occluder, cameras, threaded);
  {
    auto union_acc = objects_union.getConstAccessor();
    auto revealed_acc = revealed->getAccessor();
    const double t_over_u = h_t / h_u;
    ForEachActiveVoxel(*concavity, concavity->evalActiveVoxelBoundingBox(), [&](const openvdb::Coord& ijk, bool) {
      const openvdb::Coord u(SourceIndex(ijk.x(), t_over_u), SourceIndex(ijk.y(), t_over_u),
                             SourceIndex(ijk.z(), t_over_u));
      if (union_acc.isValueOn(u)) revealed_acc.setValueOn(ijk, true);
    });
  }

  // Score the revealed voxels on the map lattice.
  const openvdb::BoolGrid::Ptr near = TruthWithinOneMapVoxel(true_occluder, h_t, h_m);
  auto near_acc = near->getConstAccessor();
  auto p_acc = p_occluder.getConstAccessor();
  auto r_acc = reliability.getConstAccessor();
  const double t_over_m = h_t / h_m;
  ConcavityCounts& total = score.total;
  total.concavity_voxels = static_cast<std::int64_t>(concavity->activeVoxelCount());
  ForEachActiveVoxel(*revealed, revealed->evalActiveVoxelBoundingBox(), [&](const openvdb::Coord& ijk, bool) {
    const openvdb::Coord m(SourceIndex(ijk.x(), t_over_m), SourceIndex(ijk.y(), t_over_m),
                           SourceIndex(ijk.z(), t_over_m));
    const bool scored = !near_acc.isValueOn(m);
    const float p = p_acc.getValue(m);
    const bool raw = p > thresholds.p_occluder;
    const bool reliable = raw && r_acc.getValue(m) > thresholds.reliability;
    const bool observed_free = p_acc.isValueOn(m) && !raw;
    auto add = [&](ConcavityCounts* c) {
      ++c->revealed_voxels;
      if (!scored) return;
      ++c->scored_voxels;
      c->raw_occluder += raw ? 1 : 0;
      c->reliable_occluder += reliable ? 1 : 0;
      c->observed_free += observed_free ? 1 : 0;
    };
    add(&total);
    for (size_t b = 0; b < boxes.size(); ++b)
      if (boxes[b].isInside(ijk)) add(&score.components[b].counts);
  });
  FinishFractions(&total);
  for (auto& c : score.components) FinishFractions(&c.counts);
  score.revealed_m3 = static_cast<double>(total.revealed_voxels) * h_t * h_t * h_t;
  return score;
}

}  // namespace obscura::eval
