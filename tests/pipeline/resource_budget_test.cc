// SPDX-License-Identifier: Apache-2.0
/// @file resource_budget_test.cc
/// @brief The worst-case estimate of `reconstruct` and the budget check (resource_budget.h).
#include "obscura/pipeline/resource_budget.h"

#include <gtest/gtest.h>

#include "obscura/core/error.h"
#include "obscura/occluder/occluder_map.h"

namespace obscura {
namespace {

Scene BoxScene(double size_m, double voxel_m, int cameras = 4, int width = 640, int height = 480) {
  Scene s;
  s.scene_file = "/data/box/scene.yaml";
  s.volume.min_m = Eigen::Vector3d::Zero();
  s.volume.max_m = Eigen::Vector3d::Constant(size_m);
  s.volume.voxel_size_m = voxel_m;
  for (int c = 0; c < cameras; ++c) {
    Camera cam;
    cam.name = "cam" + std::to_string(c);
    cam.image_width = width;
    cam.image_height = height;
    s.cameras.push_back(cam);
  }
  return s;
}

TEST(ResourceBudget, EstimateAddsTheHullGridsTheMapAndTheImages) {
  const Scene s = BoxScene(1.0, 0.1, 2, 100, 50);  // 11^3 voxels
  ResourceJob job;
  job.frames_held = 4;
  job.occluder_resolution_m = 0.25;  // 5^3 voxels
  job.occluder_max_map_mb = 0;
  job.dense = true;
  const ResourceEstimate e = EstimateResources(s, job);
  EXPECT_DOUBLE_EQ(e.lattice_voxels, 1331);
  EXPECT_DOUBLE_EQ(e.hull_bytes, 1331 * kHullBytesPerVoxel * 2 * 4);
  job.dense = false;
  EXPECT_DOUBLE_EQ(EstimateResources(s, job).hull_bytes, 1331 * kHullBytesPerVoxel * 2 * kSparseStoredFraction);
  EXPECT_DOUBLE_EQ(e.occluder_bytes, 125 * OccluderMap::kBytesPerVoxel);
  EXPECT_DOUBLE_EQ(e.image_bytes, 2 * 100 * 50 * 15.0 * 4);
  job.occluder = false;
  EXPECT_EQ(EstimateResources(s, job).occluder_bytes, 0);
}

TEST(ResourceBudget, TheOccluderMapCountsAtMostItsOwnBudget) {
  const Scene s = BoxScene(10.0, 0.1);
  ResourceJob job;
  job.occluder_resolution_m = 0.01;  // 1e9 voxels: coarsened to fit max_map_mb
  job.occluder_max_map_mb = 1536;
  EXPECT_DOUBLE_EQ(EstimateResources(s, job).occluder_bytes, 1536.0 * 1024 * 1024);
}

TEST(ResourceBudget, LatticeCountIsSafeForAnyVoxelSize) {
  const Scene s = BoxScene(10.0, 1e-9);
  EXPECT_GT(LatticeVoxels(s.volume), 1e30);  // no int overflow
  EXPECT_TRUE(std::isfinite(LatticeVoxels(s.volume)));
}

TEST(ResourceBudget, TerabyteVoxelSizeIsRefusedNamingTheKeyAndTheOption) {
  const Scene s = BoxScene(10.0, 0.0005);  // 8e12 voxels
  try {
    CheckResourceBudget(s, {}, {});
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/data/box/scene.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("key 'voxel_size'"), std::string::npos) << what;
    EXPECT_NE(what.find("8e+12 voxels"), std::string::npos) << what;
    EXPECT_NE(what.find("--max-voxels"), std::string::npos) << what;
  }
}

TEST(ResourceBudget, MemoryBudgetRefusesWithTheEstimate) {
  const Scene s = BoxScene(6.0, 0.01);  // 3.6e8 voxels, under the voxel budget
  ResourceBudgetOptions budget;
  budget.memory_budget_gib = 0.5;
  try {
    CheckResourceBudget(s, {}, budget);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("could need"), std::string::npos) << what;
    EXPECT_NE(what.find("over the memory budget of 0.50 GiB (--memory-budget)"), std::string::npos) << what;
  }
  budget.memory_budget_gib = 64;
  EXPECT_NO_THROW(CheckResourceBudget(s, {}, budget));
}

TEST(ResourceBudget, ThePresetsFitAnEightGibMachine) {
  // plaza (6 x 6 x 2.2 m at 2 cm, 9 cameras) and courtyard (40 x 40 x 4 m at 2 cm, 805 M voxels,
  // 12 cameras 1280x720; measured peak RSS 1.4-3.9 GB with the occluder) fit an 8 GiB machine.
  ResourceBudgetOptions budget;
  budget.memory_budget_gib = 8;
  EXPECT_NO_THROW(CheckResourceBudget(BoxScene(6.0, 0.02, 9, 720, 480), {}, budget));
  Scene courtyard = BoxScene(40.0, 0.02, 12, 1280, 720);
  courtyard.volume.max_m.z() = 4.0;
  ResourceJob job;
  job.frames_held = 6;
  EXPECT_NO_THROW(CheckResourceBudget(courtyard, job, budget));
  job.dense = true;  // dense courtyard cannot be held (docs/volume.md): refused
  EXPECT_THROW(CheckResourceBudget(courtyard, job, budget), InputError);
}

TEST(ResourceBudget, OptionsCheck) {
  std::string error;
  ResourceBudgetOptions o;
  EXPECT_TRUE(o.Check(&error));
  o.memory_budget_gib = -1;
  EXPECT_FALSE(o.Check(&error));
  o.memory_budget_gib = 0;
  o.max_voxels = std::nan("");
  EXPECT_FALSE(o.Check(&error));
}

}  // namespace
}  // namespace obscura
