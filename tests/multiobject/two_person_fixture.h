// SPDX-License-Identifier: Apache-2.0
/// @file two_person_fixture.h
/// @brief Shared analytic scene of the multiobject tests: persons (vertical cylinders of uniform,
///        distinct colours) seen by a ring of cameras, and the inference inputs built from it.
#pragma once

#include <vector>

#include "obscura/appearance/background_model.h"
#include "obscura/multiobject/analytic_scene.h"
#include "obscura/multiobject/coarse_inference.h"
#include "obscura/multiobject/mixed_pixel_terms.h"
#include "obscura/multiobject/sparse_labels.h"

namespace obscura::multiobject::testing {

struct SceneInputs {
  std::vector<Camera> cameras;
  std::vector<AnalyticPerson> persons;
  AnalyticViews views;
  ActiveVoxels active;              // voxels of the box where the single-label hull p >= 0.05
  VoxelProjections projections;
  LabelDistributions hull;          // single-label hull (labels ∅, U) at the active voxels
  std::vector<MixedPixelTerms> terms;  // |L| = persons + 2
  LabelDistributions uniform_priors;   // p(∅) = 0.5, the rest split evenly
};

/// Builds the inputs; the box is [-1.2, 1.2]^2 x [0, 1.8] m at voxel_size_m.
inline SceneInputs BuildScene(std::vector<AnalyticPerson> persons, int cameras_count,
                              double voxel_size_m, int width = 160, int height = 120,
                              double focal_px = 100) {
  SceneInputs s;
  s.persons = std::move(persons);
  s.cameras = MakeRingCameras(cameras_count, 4.0, 2.5, Eigen::Vector3d(0, 0, 0.9), width, height, focal_px);
  s.views = RenderAnalyticViews(s.cameras, s.persons, 3.0, 7);
  const Eigen::Vector3i lo = (Eigen::Vector3d(-1.2, -1.2, 0.0) / voxel_size_m).array().round().cast<int>();
  const Eigen::Vector3i hi = (Eigen::Vector3d(1.2, 1.2, 1.8) / voxel_size_m).array().round().cast<int>();
  const ActiveVoxels box = ActiveVoxelsInBox(lo, hi, voxel_size_m);
  SensorOptions sensor;
  const int n = cameras_count;
  // Single-label hull: labels {∅, U} (eq. 24 with one dynamic label).
  {
    const VoxelProjections p = ProjectVoxels(s.cameras, box);
    std::vector<MixedPixelTerms> t(n);
    for (int i = 0; i < n; ++i)
      t[i] = ComputeMixedPixelTerms(s.views.log_background[i], {}, kLogUniformColorDensity, p.roi[i], sensor);
    LabelDistributions prior;
    prior.Resize(box.size(), 2);
    for (size_t v = 0; v < box.size(); ++v) prior.Row(v)[0] = prior.Row(v)[1] = 0.5f;
    const LabelDistributions hull = ComputeCoarsePosteriors(p, t, prior);
    s.active.voxel_size_m = voxel_size_m;
    for (size_t v = 0; v < box.size(); ++v)
      if (hull.Row(v)[1] >= 0.05f) {
        s.active.ijk.push_back(box.ijk[v]);
        s.hull.p.push_back(hull.Row(v)[0]);
        s.hull.p.push_back(hull.Row(v)[1]);
      }
    s.hull.num_labels = 2;
  }
  s.projections = ProjectVoxels(s.cameras, s.active);
  const int m = static_cast<int>(s.persons.size());
  s.terms.resize(n);
  for (int i = 0; i < n; ++i) {
    std::vector<cv::Mat> log_objects;
    for (const AnalyticPerson& p : s.persons)
      log_objects.push_back(UniformColorModel(p.bgr, 8.0, p.label, s.cameras[i].name).LogLikelihood(s.views.bgr[i]));
    s.terms[i] = ComputeMixedPixelTerms(s.views.log_background[i], log_objects, kLogUniformColorDensity,
                                        s.projections.roi[i], sensor);
  }
  s.uniform_priors.Resize(s.active.size(), m + 2);
  for (size_t v = 0; v < s.active.size(); ++v) {
    float* r = s.uniform_priors.Row(v);
    r[0] = 0.5f;
    for (int l = 1; l < m + 2; ++l) r[l] = 0.5f / (m + 1);
  }
  return s;
}

/// Argmax label index of a row if its p >= 0.5, else -1.
inline int ArgmaxLabel(const float* row, int L) {
  int best = 0;
  for (int l = 1; l < L; ++l)
    if (row[l] > row[best]) best = l;
  return row[best] >= 0.5f ? best : -1;
}

}  // namespace obscura::multiobject::testing
