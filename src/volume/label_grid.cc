// SPDX-License-Identifier: Apache-2.0
/// @file label_grid.cc
/// @brief Argmax label grid (see label_grid.h). The running (best posterior, label) pair is a
///        Vec2SGrid combined input by input with Tree::combineExtended, which keeps tiles where both
///        sides are tiles and splits them only where topologies differ, so large coarse tiles of
///        the hull (e.g. unseen space at the prior) are never voxelized. (OpenVDB 10 has no
///        Vec2SGrid alias, hence the explicit Tree4.)
#include "obscura/volume/label_grid.h"

#include <openvdb/tools/Prune.h>
#include <openvdb/tools/ValueTransformer.h>

#include <stdexcept>

namespace obscura {
namespace {

using PairTree = openvdb::tree::Tree4<openvdb::Vec2s, 5, 4, 3>::Type;
using PairGrid = openvdb::Grid<PairTree>;  // (best posterior, label)

// Writes one value for a voxel or a whole tile through an accessor of the output tree.
template <typename IterT, typename AccessorT, typename ValueT>
void SetValueOrTile(const IterT& it, AccessorT& acc, const ValueT& v) {
  if (it.isVoxelValue()) {
    acc.setValue(it.getCoord(), v);
  } else {
    openvdb::CoordBBox bbox;
    it.getBoundingBox(bbox);
    acc.tree().fill(bbox, v, true);
  }
}

}  // namespace

openvdb::FloatGrid::Ptr BuildLabelGrid(const std::vector<openvdb::FloatGrid::ConstPtr>& p_object,
                                       const openvdb::FloatGrid::ConstPtr& p_unknown, double threshold) {
  std::vector<std::pair<openvdb::FloatGrid::ConstPtr, float>> inputs;  // grid, label value
  for (size_t k = 0; k < p_object.size(); ++k)
    if (p_object[k]) inputs.emplace_back(p_object[k], static_cast<float>(k + 1));
  if (p_unknown) inputs.emplace_back(p_unknown, -1.0f);

  auto label = openvdb::FloatGrid::create(0.0f);
  label->setName("label");
  label->setGridClass(openvdb::GRID_FOG_VOLUME);
  if (inputs.empty()) return label;
  label->setTransform(inputs.front().first->transform().copy());
  for (const auto& in : inputs)
    if (in.first->transform() != inputs.front().first->transform())
      throw std::invalid_argument("BuildLabelGrid: input grids '" + in.first->getName() + "' and '" +
                                  inputs.front().first->getName() + "' have different transforms");

  auto best = PairGrid::create(openvdb::Vec2s(0.0f, 0.0f));
  for (const auto& [grid, lab] : inputs) {
    auto pairs = PairGrid::create(openvdb::Vec2s(0.0f, 0.0f));
    const float label_value = lab;
    openvdb::tools::transformValues(
        grid->cbeginValueOn(), *pairs,
        [label_value](const openvdb::FloatGrid::ValueOnCIter& it, PairGrid::Accessor& acc) {
          SetValueOrTile(it, acc, openvdb::Vec2s(*it, label_value));
        },
        /*threaded=*/false);
    // Keep the larger posterior; on ties the earlier input (lower label, objects before U) wins.
    best->tree().combineExtended(pairs->tree(), [](openvdb::CombineArgs<openvdb::Vec2s>& args) {
      const bool a_on = args.aIsActive(), b_on = args.bIsActive();
      const bool take_b = b_on && (!a_on || args.b()[0] > args.a()[0]);
      args.setResult(take_b ? args.b() : args.a());
      args.setResultIsActive(a_on || b_on);
    });
  }
  const float t = static_cast<float>(threshold);
  auto out = label->getAccessor();
  for (auto it = best->cbeginValueOn(); it; ++it) {
    const openvdb::Vec2s v = *it;
    if (v[0] >= t) SetValueOrTile(it, out, v[1]);
  }
  openvdb::tools::prune(label->tree());
  return label;
}

}  // namespace obscura
