// SPDX-License-Identifier: Apache-2.0
/// @file dynamic_vdb.cc
/// @brief dynamic.vdb I/O (see dynamic_vdb.h).
#include "obscura/volume/dynamic_vdb.h"

#include <openvdb/io/File.h>

#include <string>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/volume/label_grid.h"
#include "obscura/volume/vdb_header.h"

namespace obscura {
namespace {

openvdb::FloatGrid::Ptr Prepared(const openvdb::FloatGrid::Ptr& grid, const std::string& name, int frame, double time_s,
                                 const openvdb::math::Transform::Ptr& transform) {
  openvdb::FloatGrid::Ptr out = grid ? grid->copy() : openvdb::FloatGrid::create(0.0f);  // shares the tree
  out->clearMetadata();
  out->setName(name);
  out->setGridClass(openvdb::GRID_FOG_VOLUME);
  out->setTransform(transform->copy());
  out->insertMeta("frame", openvdb::Int32Metadata(frame));
  out->insertMeta("time_s", openvdb::FloatMetadata(static_cast<float>(time_s)));
  return out;
}

}  // namespace

void WriteDynamicVdb(const std::filesystem::path& path, const DynamicFrameGrids& grids, double voxel_size_m) {
  openvdb::initialize();
  const auto transform = openvdb::math::Transform::createLinearTransform(voxel_size_m);
  openvdb::GridPtrVec out;
  for (size_t k = 0; k < grids.p_object.size(); ++k)
    out.push_back(Prepared(grids.p_object[k], "p_object_" + std::to_string(k + 1), grids.frame, grids.time_s, transform));
  out.push_back(Prepared(grids.p_unknown, "p_unknown", grids.frame, grids.time_s, transform));
  openvdb::FloatGrid::Ptr label = grids.label;
  if (!label) {
    std::vector<openvdb::FloatGrid::ConstPtr> objects;
    for (size_t k = 0; k + 1 < out.size(); ++k) objects.push_back(openvdb::gridConstPtrCast<openvdb::FloatGrid>(out[k]));
    label = BuildLabelGrid(objects, grids.p_unknown ? openvdb::gridConstPtrCast<openvdb::FloatGrid>(out.back()) : nullptr);
  }
  out.push_back(Prepared(label, "label", grids.frame, grids.time_s, transform));
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    openvdb::io::File file(tmp.string());
    file.write(out);
    file.close();
  });
}

DynamicFrameGrids ReadDynamicVdb(const std::filesystem::path& path) {
  openvdb::initialize();
  DynamicFrameGrids result;
  openvdb::GridPtrVecPtr grids;
  if (const std::string problem = VdbHeaderProblem(path); !problem.empty())
    throw InputError(path.string() + ": cannot read OpenVDB file (" + problem + ")");
  try {
    openvdb::io::File file(path.string());
    file.open();
    grids = file.getGrids();
    file.close();
  } catch (const openvdb::Exception& e) {
    throw InputError(path.string() + ": cannot read OpenVDB file (" + e.what() + ")");
  }
  for (const openvdb::GridBase::Ptr& base : *grids) {
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid) throw InputError(path.string() + ": grid '" + base->getName() + "' is not a FloatGrid");
    const std::string name = grid->getName();
    if (const auto frame = grid->getMetadata<openvdb::Int32Metadata>("frame")) result.frame = frame->value();
    if (const auto t = grid->getMetadata<openvdb::FloatMetadata>("time_s")) result.time_s = t->value();
    if (name == "label") {
      result.label = grid;
    } else if (name == "p_unknown") {
      result.p_unknown = grid;
    } else if (name.rfind("p_object_", 0) == 0) {
      const int k = std::atoi(name.c_str() + 9);
      if (k < 1) throw InputError(path.string() + ": bad object grid name '" + name + "' (expected p_object_<k>, k >= 1)");
      if (result.p_object.size() < static_cast<size_t>(k)) result.p_object.resize(k);
      result.p_object[k - 1] = grid;
    }
  }
  if (!result.label) throw InputError(path.string() + ": no 'label' grid (expected the dynamic.vdb of outputs.md)");
  return result;
}

}  // namespace obscura
