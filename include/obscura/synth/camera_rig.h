// SPDX-License-Identifier: Apache-2.0
/// @file camera_rig.h
/// @brief Look-at cameras for synthetic rigs (rings, arcs, single cameras).
#pragma once

#include <Eigen/Core>
#include <string>

#include "obscura/core/camera.h"

namespace obscura::synth {

/// A pinhole camera at `position_in_world` looking at `target_in_world` with world +z up in the
/// image (image y down). fx = fy = (width / 2) / tan(hfov / 2); the principal point is the image
/// centre ((w - 1) / 2, (h - 1) / 2) plus `principal_offset_px`. Distortion is (k1, k2, 0, 0, 0).
/// `roll_deg` turns the image axes about the optical axis (image x towards image y), so the
/// horizon is tilted in the image.
Camera MakeLookAtCamera(const std::string& name, const Eigen::Vector3d& position_in_world,
                        const Eigen::Vector3d& target_in_world, int width, int height, double hfov_deg,
                        const Eigen::Vector2d& principal_offset_px = Eigen::Vector2d::Zero(),
                        double k1 = 0.0, double k2 = 0.0, double roll_deg = 0.0);

}  // namespace obscura::synth
