// SPDX-License-Identifier: Apache-2.0
/// @file plot_view_occlusion.cc
/// @brief Occluded part of the reprojection and the IoU on the visible part (see plot_view_occlusion.h).
#include "obscura/report/plot_view_occlusion.h"

#include <tbb/parallel_for.h>

#include <opencv2/imgproc.hpp>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "obscura/report/reprojection.h"

namespace obscura {

std::vector<cv::Mat> OccludedReprojection(const openvdb::FloatGrid& p_object, float threshold,
                                          const std::vector<Camera>& cameras,
                                          const std::vector<FrontOccluderBuffer>& front, double p_front_min) {
  if (front.size() != cameras.size())
    throw std::invalid_argument("OccludedReprojection: one occluder buffer per camera needed");
  if (!(p_front_min > 0 && p_front_min <= 1)) throw std::invalid_argument("OccludedReprojection: p_front_min in (0, 1]");
  const std::vector<openvdb::Coord> boundary = OccupiedBoundaryVoxels(p_object, threshold);
  const double voxel_size_m = p_object.voxelSize()[0];
  std::vector<cv::Mat> out(cameras.size());
  tbb::parallel_for(size_t(0), cameras.size(), [&](size_t v) {
    std::vector<openvdb::Coord> hidden, visible;
    for (const openvdb::Coord& ijk : boundary) {
      const openvdb::Vec3d p = p_object.transform().indexToWorld(ijk);
      // Sect. 3.1.6: p(Ô), the reliable occluder in front of X in this view.
      const bool behind = front[v].PFrontOfPoint(cameras[v], Eigen::Vector3d(p.x(), p.y(), p.z())) >= p_front_min;
      (behind ? hidden : visible).push_back(ijk);
    }
    cv::Mat occluded = RasterizeVoxels(hidden, voxel_size_m, cameras[v]);
    if (!hidden.empty()) occluded.setTo(0, RasterizeVoxels(visible, voxel_size_m, cameras[v]));
    out[v] = occluded;
  });
  return out;
}

double MaskIoUOutside(const cv::Mat& a, const cv::Mat& b, const cv::Mat& excluded) {
  if (excluded.empty()) return MaskIoU(a, b);
  CV_Assert(a.type() == CV_8UC1 && b.type() == CV_8UC1 && excluded.type() == CV_8UC1 && a.size() == b.size() &&
            a.size() == excluded.size());
  const cv::Mat keep = excluded < 128;
  const cv::Mat in_a = (a >= 128) & keep, in_b = (b >= 128) & keep;
  const double inter = cv::countNonZero(in_a & in_b), uni = cv::countNonZero(in_a | in_b);
  return uni == 0 ? 1.0 : inter / uni;
}

cv::Mat DrawOccludedPart(const cv::Mat& image_bgr, const cv::Mat& occluded, const cv::Scalar& colour_bgr) {
  cv::Mat out;
  if (image_bgr.channels() == 1) cv::cvtColor(image_bgr, out, cv::COLOR_GRAY2BGR);
  else out = image_bgr.clone();
  if (occluded.empty() || cv::countNonZero(occluded >= 128) == 0) return out;
  CV_Assert(occluded.type() == CV_8UC1 && occluded.size() == out.size());
  cv::Mat hatch(out.size(), CV_8UC1, cv::Scalar(0));
  for (int d = -out.rows; d < out.cols; d += 6)
    cv::line(hatch, cv::Point(d, out.rows), cv::Point(d + out.rows, 0), cv::Scalar(255), 1, cv::LINE_8);
  out.setTo(colour_bgr, hatch & (occluded >= 128));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(occluded >= 128, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(out, contours, -1, colour_bgr, 1, cv::LINE_AA);
  return out;
}

std::string ReprojectionCellHtml(double iou, double iou_visible, double occluded_fraction) {
  char buf[160];
  if (occluded_fraction <= 0) {
    std::snprintf(buf, sizeof(buf), "<td>%.3f</td>", iou);
  } else {
    std::snprintf(buf, sizeof(buf),
                  "<td class=\"occluded\" title=\"plain IoU %.3f; %.0f%% of the reprojection is behind the "
                  "occluder\"><b>%.3f</b> <small>(all %.3f, %.0f%% hidden)</small></td>",
                  iou, 100 * occluded_fraction, iou_visible, iou, 100 * occluded_fraction);
  }
  return buf;
}

std::string ReprojectionTableNoteHtml() {
  return "<p>Where the occluder map's reliable occluder (R &gt; 0.8, eq. 12) stands between a camera and the "
         "reconstruction, the camera cannot see that part of the person: its reference silhouette is cut "
         "there, rightly. Those pixels are hatched in cyan on the contact sheet and left out of the IoU: the "
         "bold number is the IoU on the visible part; in brackets the IoU over all pixels and the share of the "
         "reprojection that is hidden. A low plain IoU with a high visible one is the method at work "
         "(the person is reconstructed whole from the other views), not an error.</p>\n";
}

}  // namespace obscura
