// SPDX-License-Identifier: Apache-2.0
/// @file eval_dataset.h
/// @brief Test helpers for `eval`: a dataset with gt/ and a result folder written voxel by voxel.
///
/// The dataset has a 1 m cube volume [-0.5, 0.5]^2 x [0, 1] at 2 cm (indices -25..25, 0..50),
/// a scene.yaml (masks given, so no background is needed) and a calibration of two cameras. Ground
/// truth and results are FloatGrids on the outputs.md lattice written with openvdb::io::File, so
/// the tests never depend on the synthetic generator.
#pragma once

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include <cstdio>
#include <string>
#include <vector>

#include "core/test_dataset.h"

namespace obscura::testing {

constexpr double kEvalVoxelM = 0.02;

inline std::string Frame6(int frame) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d", frame);
  return name;
}

/// An empty FloatGrid named `name` with voxel size `voxel_size_m` (outputs.md lattice).
inline openvdb::FloatGrid::Ptr EmptyGrid(const std::string& name, double voxel_size_m = kEvalVoxelM,
                                         float background = 0.0f) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(background);
  grid->setName(name);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel_size_m));
  return grid;
}

/// Sets every voxel of the inclusive index box to `value` (voxel by voxel: no tiles).
inline void SetBox(openvdb::FloatGrid& grid, const openvdb::CoordBBox& box, float value) {
  auto acc = grid.getAccessor();
  for (auto it = box.begin(); it; ++it) acc.setValueOn(*it, value);
}

inline openvdb::CoordBBox Box(int x0, int y0, int z0, int x1, int y1, int z1) {
  return openvdb::CoordBBox(openvdb::Coord(x0, y0, z0), openvdb::Coord(x1, y1, z1));
}

inline void WriteGrids(const std::filesystem::path& path, const openvdb::GridPtrVec& grids) {
  std::filesystem::create_directories(path.parent_path());
  openvdb::io::File file(path.string());
  file.write(grids);
  file.close();
}

/// Two cameras looking along +x and +y at the volume centre.
inline std::vector<Camera> EvalCameras() {
  return {LookAtCamera("cam0", {-2.0137, 0.0311, 0.5173}, {0, 0, 0.5}, 64, 48, 40),
          LookAtCamera("cam1", {0.0213, -2.0419, 0.4871}, {0, 0, 0.5}, 64, 48, 40)};
}

/// A dataset folder with scene.yaml + calib (frames 0..frames-1) and helpers for gt/ and results.
class EvalDataset {
 public:
  explicit EvalDataset(int frames) : frames_(frames) {
    WriteCamerasOpenCv(dir_ / "dataset/calib/cameras.yaml", EvalCameras());
    WriteText(dir_ / "dataset/scene.yaml",
              "name: evaltest\n"
              "calibration: calib/cameras.yaml\n"
              "frames: \"frames/{camera}/{frame:06d}.png\"\n"
              "masks: \"masks/{camera}/{frame:06d}.png\"\n"
              "frame_range: [0, " + std::to_string(frames - 1) + "]\n"
              "volume:\n"
              "  min: [-0.5, -0.5, 0.0]\n"
              "  max: [0.5, 0.5, 1.0]\n"
              "voxel_size: 0.02\n");
  }
  std::filesystem::path dataset() const { return dir_ / "dataset"; }
  std::filesystem::path result() const { return dir_ / "result"; }
  int frames() const { return frames_; }

  void WriteTruth(int frame, openvdb::FloatGrid::Ptr label) {
    label->setName("label");
    WriteGrids(dataset() / "gt/occupancy" / (Frame6(frame) + ".vdb"), {label});
  }
  /// Writes the result's dynamic.vdb with only the `label` grid (all the evaluator reads).
  void WriteResult(int frame, openvdb::FloatGrid::Ptr label) {
    label->setName("label");
    WriteGrids(result() / "frames" / Frame6(frame) / "dynamic.vdb", {label});
  }
  void WriteTruthOccluder(openvdb::FloatGrid::Ptr occluder) {
    occluder->setName("occluder");
    WriteGrids(dataset() / "gt/occluder.vdb", {occluder});
  }
  void WriteResultOccluder(openvdb::FloatGrid::Ptr p_occluder, openvdb::FloatGrid::Ptr reliability) {
    p_occluder->setName("p_occluder");
    reliability->setName("reliability");
    WriteGrids(result() / "occluder/occluder.vdb", {p_occluder, reliability});
  }
  /// Empty true and predicted occluders, for tests about dynamic objects.
  void WriteEmptyOccluders() {
    WriteTruthOccluder(EmptyGrid("occluder"));
    WriteResultOccluder(EmptyGrid("p_occluder", kEvalVoxelM, 0.1f), EmptyGrid("reliability"));
  }

 private:
  TempDir dir_;
  int frames_;
};

}  // namespace obscura::testing
