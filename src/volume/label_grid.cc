// SPDX-License-Identifier: Apache-2.0
/// @file label_grid.cc
/// @brief Argmax label grid over the union of the inputs' active voxels (see label_grid.h).
#include "obscura/volume/label_grid.h"

#include <openvdb/tools/Prune.h>

#include <stdexcept>

namespace obscura {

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

  // Union of the active topologies, tiles voxelized so that each voxel is decided on its own.
  openvdb::MaskGrid mask(false);
  for (const auto& in : inputs) mask.tree().topologyUnion(in.first->tree());
  mask.tree().voxelizeActiveTiles();

  std::vector<openvdb::FloatGrid::ConstAccessor> accessors;
  for (const auto& in : inputs) accessors.push_back(in.first->getConstAccessor());
  openvdb::FloatGrid::Accessor out = label->getAccessor();
  for (auto leaf = mask.tree().cbeginLeaf(); leaf; ++leaf) {
    for (auto v = leaf->cbeginValueOn(); v; ++v) {
      const openvdb::Coord ijk = v.getCoord();
      float best_p = -1.0f, best_label = 0.0f;
      for (size_t n = 0; n < inputs.size(); ++n) {
        const float p = accessors[n].getValue(ijk);
        if (p > best_p) {
          best_p = p;
          best_label = inputs[n].second;
        }
      }
      if (best_p >= threshold) out.setValue(ijk, best_label);
    }
  }
  openvdb::tools::prune(label->tree());
  return label;
}

}  // namespace obscura
