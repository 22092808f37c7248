// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/volume_spec.h"

#include <cmath>

namespace obscura {

Eigen::Vector3i VolumeSpec::IndexMin() const {
  Eigen::Vector3i r;
  for (int a = 0; a < 3; ++a) r[a] = static_cast<int>(std::ceil(min_m[a] / voxel_size_m - 1e-9));
  return r;
}

Eigen::Vector3i VolumeSpec::IndexMax() const {
  Eigen::Vector3i r;
  for (int a = 0; a < 3; ++a) r[a] = static_cast<int>(std::floor(max_m[a] / voxel_size_m + 1e-9));
  return r;
}

Eigen::Vector3i VolumeSpec::Dims() const {
  return (IndexMax() - IndexMin() + Eigen::Vector3i::Ones()).cwiseMax(0);
}

std::int64_t VolumeSpec::VoxelCount() const {
  const Eigen::Vector3i d = Dims();
  return static_cast<std::int64_t>(d.x()) * d.y() * d.z();
}

}  // namespace obscura
