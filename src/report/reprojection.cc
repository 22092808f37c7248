// SPDX-License-Identifier: Apache-2.0
/// @file reprojection.cc
/// @brief Boundary-voxel rasterization of a reconstruction into the cameras (see reprojection.h).
#include "obscura/report/reprojection.h"

#include <tbb/parallel_for.h>

#include <opencv2/imgproc.hpp>

namespace obscura {

std::vector<openvdb::Coord> OccupiedBoundaryVoxels(const openvdb::FloatGrid& grid, float threshold) {
  // The occupied set as a mask tree, tiles expanded so that every occupied voxel is a voxel.
  openvdb::MaskGrid::Ptr mask = openvdb::MaskGrid::create(false);
  for (auto it = grid.cbeginValueOn(); it; ++it) {
    if (!(*it >= threshold)) continue;
    if (it.isVoxelValue()) {
      mask->tree().setValueOn(it.getCoord());
    } else {
      openvdb::CoordBBox box;
      it.getBoundingBox(box);
      mask->tree().fill(box, true, true);
    }
  }
  mask->tree().voxelizeActiveTiles();
  std::vector<openvdb::Coord> boundary;
  auto acc = mask->getConstAccessor();
  static const openvdb::Coord kFaces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                           {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (auto it = mask->cbeginValueOn(); it; ++it) {
    const openvdb::Coord c = it.getCoord();
    for (const auto& d : kFaces) {
      if (!acc.isValueOn(c + d)) {
        boundary.push_back(c);
        break;
      }
    }
  }
  return boundary;
}

cv::Mat RasterizeVoxels(const std::vector<openvdb::Coord>& voxels, double voxel_size_m,
                        const Camera& camera) {
  cv::Mat out(camera.image_height, camera.image_width, CV_8UC1, cv::Scalar(0));
  constexpr int kShift = 4;  // 1/16 pixel
  constexpr double kScale = 1 << kShift;
  const double h = 0.5 * voxel_size_m;
  std::vector<cv::Point> corners(8), hull;
  for (const openvdb::Coord& c : voxels) {
    const Eigen::Vector3d center(c.x() * voxel_size_m, c.y() * voxel_size_m, c.z() * voxel_size_m);
    bool ok = true;
    for (int k = 0; k < 8 && ok; ++k) {
      const Eigen::Vector3d corner = center + Eigen::Vector3d((k & 1) ? h : -h, (k & 2) ? h : -h,
                                                              (k & 4) ? h : -h);
      Eigen::Vector2d px;
      ok = camera.Project(corner, &px);
      // Far outside the image the fixed-point coordinates would overflow: skip such voxels.
      if (ok && (std::abs(px.x()) > 1e6 || std::abs(px.y()) > 1e6)) ok = false;
      if (ok) corners[k] = cv::Point(static_cast<int>(std::lround(px.x() * kScale)),
                                     static_cast<int>(std::lround(px.y() * kScale)));
    }
    if (!ok) continue;
    cv::convexHull(corners, hull);
    cv::fillConvexPoly(out, hull, cv::Scalar(255), cv::LINE_8, kShift);
  }
  return out;
}

std::vector<cv::Mat> ReprojectOccupancy(const openvdb::FloatGrid& grid, float threshold,
                                        const std::vector<Camera>& cameras) {
  const std::vector<openvdb::Coord> boundary = OccupiedBoundaryVoxels(grid, threshold);
  const double voxel_size_m = grid.voxelSize()[0];
  std::vector<cv::Mat> out(cameras.size());
  tbb::parallel_for(size_t(0), cameras.size(),
                    [&](size_t i) { out[i] = RasterizeVoxels(boundary, voxel_size_m, cameras[i]); });
  return out;
}

double MaskCoverage(const cv::Mat& covered, const cv::Mat& reference) {
  CV_Assert(covered.type() == CV_8UC1 && reference.type() == CV_8UC1 && covered.size() == reference.size());
  const cv::Mat ref = reference >= 128;
  const int total = cv::countNonZero(ref);
  if (total == 0) return 1.0;
  const cv::Mat both = (covered >= 128) & ref;
  return static_cast<double>(cv::countNonZero(both)) / total;
}

double MaskIoU(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.type() == CV_8UC1 && b.type() == CV_8UC1 && a.size() == b.size());
  long inter = 0, uni = 0;
  for (int y = 0; y < a.rows; ++y) {
    const uint8_t* pa = a.ptr<uint8_t>(y);
    const uint8_t* pb = b.ptr<uint8_t>(y);
    for (int x = 0; x < a.cols; ++x) {
      const bool ia = pa[x] >= 128, ib = pb[x] >= 128;
      inter += ia && ib;
      uni += ia || ib;
    }
  }
  return uni == 0 ? 1.0 : static_cast<double>(inter) / static_cast<double>(uni);
}

}  // namespace obscura
