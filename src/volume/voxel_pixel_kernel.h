// SPDX-License-Identifier: Apache-2.0
/// @file voxel_pixel_kernel.h
/// @brief Vectorizable row kernel of the hull's exact evaluation: the nearest-pixel index of a run
///        of voxel centres along k (internal to the volume module).
///
/// It reproduces ProjectedView::EvidenceAt's arithmetic operation by operation (x = b + a2 k,
/// 1 / z, x / z as x * (1 / z), the distortion polynomial, K), without fused multiply-adds, so the
/// pixel chosen is bit for bit the one of the scalar path; only the order of evaluation over voxels
/// changes (branch-free, so that the compiler can vectorize it). Built for AVX2 and the baseline ISA
/// (GCC/Clang target_clones), with -fno-contract and -fno-trapping-math (CMakeLists.txt).
#pragma once

#include <cstdint>

namespace obscura::volume_internal {

/// The camera of one view in index coordinates (see projected_view.h).
struct PixelKernelCamera {
  double fx, skew, cx, fy, cy;
  double k1, k2, p1, p2, k3;
  bool distorted;
  double r2_valid;  // normalized radius^2 beyond which a distorted view sees nothing
  double min_depth_m;
  int width, height;
  int stride;  // floats per row of the evidence map (an image has < 2^31 pixels)
};

/// Nearest pixels of the voxel centres ijk, i in [i0, i0 + ni), j in [j0, j0 + nj), k in [k0, k0 + nk),
/// camera-frame point (a0 i + a1 j + t) + a2 k (ProjectedView::RowBase and EvidenceAt's order):
/// out[(di nj + dj) nk + dk] = row-major pixel index (y * stride + x) of its nearest pixel, or -1
/// where it is behind the camera, outside the valid radius or outside the image.
/// a0, a1, a2, t: 3 doubles each (columns of A = R voxel_size_m, and t).
void NearestPixelBlock(const PixelKernelCamera& cam, const double* a0, const double* a1, const double* a2,
                       const double* t, int i0, int ni, int j0, int nj, int k0, int nk, int32_t* out);

}  // namespace obscura::volume_internal
