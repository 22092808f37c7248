// SPDX-License-Identifier: Apache-2.0
/// @file view_occlusion.h
/// @brief What a known static occluder hides from one view: the input of occluder-aware dynamic
///        inference (Sect. 3.1.6) to the probabilistic hull, without the volume module depending on
///        the occluder module.
///
/// For view i and pixel x, `front_depth_m(x)` is the camera depth (metres, along the optical axis,
/// as Camera::Project reports it) of the nearest reliable occluder voxel covering x, and
/// `p_front(x)` its occluder probability p(Ô) (0 where nothing covers x; front_depth_m is +inf
/// there). A point X on x's ray with depth z > front_depth_m(x) is behind the occluder: view i's
/// silhouette term at X becomes the Sect. 3.1.6 mixture
///   e'_i = log(p + (1 - p) exp(e_i)),   p = p_front(x),
/// (occlusion_prior.h: exact when P_fa = 1 - P_d), so a certain occluder (p -> 1) makes the view
/// say nothing about X; points in front of the occluder keep e_i. Producer: the occluder module
/// (BuildViewOcclusion from an OccluderMap); consumer: ComputeProbabilisticHull.
#pragma once

#include <opencv2/core.hpp>

namespace obscura {

struct ViewOcclusion {
  cv::Mat front_depth_m;  ///< CV_32FC1, the view's image size; +inf where no occluder covers a pixel
  cv::Mat p_front;        ///< CV_32FC1, same size, p(Ô) in [0, 1]; 0 where no occluder covers a pixel
  bool Empty() const { return front_depth_m.empty(); }
};

}  // namespace obscura
