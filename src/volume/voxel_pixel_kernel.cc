// SPDX-License-Identifier: Apache-2.0
/// @file voxel_pixel_kernel.cc
/// @brief Branch-free nearest-pixel block kernel (voxel_pixel_kernel.h).
#include "volume/voxel_pixel_kernel.h"

#include "obscura/core/vector_clones.h"  // the helpers are OBSCURA_INLINE: compiled for each clone's ISA

namespace obscura::volume_internal {
namespace {

// One row along k: N voxels (N > 0 a compile-time count, so that the loop is one vector), or n.
template <bool kDistorted, int N>
OBSCURA_INLINE void Row(const PixelKernelCamera& cam, double bx, double by, double bz, double ax, double ay, double az,
                int k0, int n, int32_t* out) {
  const double fx = cam.fx, skew = cam.skew, cx = cam.cx, fy = cam.fy, cy = cam.cy;
  const double u_max = cam.width - 0.5, v_max = cam.height - 0.5;
  const int stride = cam.stride;
  const int count = N > 0 ? N : n;
  for (int t = 0; t < count; ++t) {
    const double k = static_cast<double>(k0 + t);
    const double x = bx + ax * k, y = by + ay * k, z = bz + az * k;
    const double inv_z = 1.0 / z;
    const double nx = x * inv_z, ny = y * inv_z;
    double dx = nx, dy = ny;
    bool valid = z > cam.min_depth_m;
    if (kDistorted) {
      // Camera::Distort, term by term (as ProjectedView::EvidenceAt).
      const double r2 = nx * nx + ny * ny;
      const double radial = 1.0 + r2 * (cam.k1 + r2 * (cam.k2 + r2 * cam.k3));
      dx = nx * radial + 2.0 * cam.p1 * nx * ny + cam.p2 * (r2 + 2.0 * nx * nx);
      dy = ny * radial + cam.p1 * (r2 + 2.0 * ny * ny) + 2.0 * cam.p2 * nx * ny;
      valid = valid & (r2 <= cam.r2_valid);
    }
    const double u = fx * dx + skew * dy + cx;
    const double v = fy * dy + cy;
    const bool inside = valid & (u >= -0.5) & (v >= -0.5) & (u < u_max) & (v < v_max);
    // Clamped before the conversion so that the (discarded) value of an outside voxel is defined.
    const double uc = inside ? u : 0.0, vc = inside ? v : 0.0;
    const int idx = static_cast<int>(vc + 0.5) * stride + static_cast<int>(uc + 0.5);
    out[t] = inside ? idx : -1;
  }
}

template <bool kDistorted, int N>
OBSCURA_INLINE void Block(const PixelKernelCamera& cam, const double* a0, const double* a1, const double* a2,
                  const double* t, int i0, int ni, int j0, int nj, int k0, int nk, int32_t* out) {
  for (int di = 0; di < ni; ++di) {
    const double i = i0 + di;
    for (int dj = 0; dj < nj; ++dj) {
      const double j = j0 + dj;
      // ProjectedView::RowBase: (a0 i + a1 j) + t, coefficient by coefficient.
      const double bx = a0[0] * i + a1[0] * j + t[0];
      const double by = a0[1] * i + a1[1] * j + t[1];
      const double bz = a0[2] * i + a1[2] * j + t[2];
      Row<kDistorted, N>(cam, bx, by, bz, a2[0], a2[1], a2[2], k0, nk, out + (di * nj + dj) * nk);
    }
  }
}

template <bool kDistorted>
OBSCURA_INLINE void Dispatch(const PixelKernelCamera& cam, const double* a0, const double* a1, const double* a2,
                     const double* t, int i0, int ni, int j0, int nj, int k0, int nk, int32_t* out) {
  if (nk == 4) Block<kDistorted, 4>(cam, a0, a1, a2, t, i0, ni, j0, nj, k0, nk, out);
  else if (nk == 8) Block<kDistorted, 8>(cam, a0, a1, a2, t, i0, ni, j0, nj, k0, nk, out);
  else Block<kDistorted, 0>(cam, a0, a1, a2, t, i0, ni, j0, nj, k0, nk, out);
}

}  // namespace

OBSCURA_VECTOR_CLONES
void NearestPixelBlock(const PixelKernelCamera& cam, const double* a0, const double* a1, const double* a2,
                       const double* t, int i0, int ni, int j0, int nj, int k0, int nk, int32_t* out) {
  if (cam.distorted) Dispatch<true>(cam, a0, a1, a2, t, i0, ni, j0, nj, k0, nk, out);
  else Dispatch<false>(cam, a0, a1, a2, t, i0, ni, j0, nj, k0, nk, out);
}

}  // namespace obscura::volume_internal
