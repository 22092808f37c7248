// SPDX-License-Identifier: Apache-2.0
/// @file viewing_line_modes.h
/// @brief The viewing-line modes of Sect. 3.1.1: for a voxel X and a view, P_Ĝ = max p(G) of the
///        dynamic voxels in front of X and P_Ǧ = max p(G) behind X on X's viewing line.
///
/// "On X's viewing line" means: the cell's footprint (SplatFootprint) covers the pixel where X's
/// centre projects. "In front" means camera depth < depth(X) - exclusion_m, "behind" means depth
/// > depth(X) + exclusion_m; cells within the exclusion band are X's own neighbourhood (P_G).
/// Three implementations of the same quantities:
///  - ComputeViewingLineModes: one ViewDepthBuffer per view (the production path);
///  - ComputeViewingLineModesBruteForce: every cell tested against every query (exact oracle of
///    the definition above, O(queries x cells x views));
///  - ComputeViewingLineModesRayMarch: a ray marched per query through a lattice lookup (the
///    paper's literal definition; agrees with the others up to footprint discretization).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/occluder/view_depth_buffer.h"

namespace obscura {

struct ViewingLineMode {
  float p_front = 0;  ///< P_Ĝ
  float p_back = 0;   ///< P_Ǧ
  bool seen = false;  ///< the query projects inside the image, in front of the camera
};

/// Result index: query * cameras.size() + view.
std::vector<ViewingLineMode> ComputeViewingLineModes(const std::vector<Camera>& cameras,
                                                     const ProbabilityCells& cells,
                                                     const std::vector<Eigen::Vector3d>& queries,
                                                     double exclusion_m);

std::vector<ViewingLineMode> ComputeViewingLineModesBruteForce(
    const std::vector<Camera>& cameras, const ProbabilityCells& cells,
    const std::vector<Eigen::Vector3d>& queries, double exclusion_m);

/// Marches the ray from the camera centre through the centre of X's pixel in steps of step_m,
/// taking p_at(point) (e.g. the dynamic grid at the cell holding the point) at every sample.
std::vector<ViewingLineMode> ComputeViewingLineModesRayMarch(
    const std::vector<Camera>& cameras,
    const std::function<float(const Eigen::Vector3d& point_in_world)>& p_at,
    const std::vector<Eigen::Vector3d>& queries, double exclusion_m, double step_m,
    double max_depth_m);

}  // namespace obscura
