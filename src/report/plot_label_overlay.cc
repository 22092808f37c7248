// SPDX-License-Identifier: Apache-2.0
/// @file plot_label_overlay.cc
/// @brief Per-label overlays of the label grid on the camera images (see plot_label_overlay.h).
#include "obscura/report/plot_label_overlay.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>
#include <stdexcept>

#include "obscura/report/plot_canvas.h"
#include "obscura/report/reprojection.h"

namespace obscura {
namespace {

struct LabelSet {
  openvdb::FloatGrid::Ptr mask;  // 1 where the label is
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
};

std::map<int, LabelSet> SplitLabels(const openvdb::FloatGrid& label) {
  std::map<int, LabelSet> sets;
  std::map<int, double> weight;
  const double h = label.voxelSize()[0];
  for (auto it = label.cbeginValueOn(); it; ++it) {
    const int k = static_cast<int>(std::lround(*it));
    if (k == 0) continue;
    LabelSet& s = sets[k];
    if (!s.mask) s.mask = openvdb::FloatGrid::create(0.f);
    openvdb::CoordBBox box;
    it.getBoundingBox(box);
    if (it.isVoxelValue()) s.mask->tree().setValueOn(it.getCoord(), 1.f);
    else s.mask->tree().fill(box, 1.f, true);
    const double w = static_cast<double>(box.volume());
    const openvdb::Vec3d c = (box.min().asVec3d() + box.max().asVec3d()) * 0.5 * h;
    s.centroid_m += w * Eigen::Vector3d(c.x(), c.y(), c.z());
    weight[k] += w;
  }
  for (auto& [k, s] : sets) s.centroid_m /= weight[k];
  return sets;
}

}  // namespace

std::vector<int> LabelsInGrid(const openvdb::FloatGrid& label) {
  std::set<int> labels;
  for (auto it = label.cbeginValueOn(); it; ++it) {
    const int k = static_cast<int>(std::lround(*it));
    if (k != 0) labels.insert(k);
  }
  return {labels.begin(), labels.end()};
}

cv::Mat RenderLabelOverlay(const cv::Mat& image, const openvdb::FloatGrid& label, const Camera& camera,
                           int width_px, double alpha) {
  if (image.empty() || width_px < 1 || !(alpha >= 0 && alpha <= 1))
    throw std::invalid_argument("RenderLabelOverlay: empty image, width < 1 or alpha outside [0, 1]");
  cv::Mat bgr;
  if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else bgr = image;
  const double scale = static_cast<double>(width_px) / bgr.cols;
  const cv::Size thumb_size(width_px, std::max(1, static_cast<int>(std::lround(bgr.rows * scale))));
  cv::Mat thumb;
  if (thumb_size == bgr.size()) thumb = bgr.clone();
  else cv::resize(bgr, thumb, thumb_size, 0, 0, cv::INTER_AREA);

  std::map<int, LabelSet> sets = SplitLabels(label);
  // Painter's order: farthest centroid first.
  std::vector<std::pair<double, int>> order;
  for (const auto& [k, s] : sets) order.emplace_back(-camera.PointInCamera(s.centroid_m).z(), k);
  std::sort(order.begin(), order.end());
  const double voxel_size_m = label.voxelSize()[0];
  cv::Mat owner(bgr.size(), CV_32SC1, cv::Scalar(0));  // label drawn at each full-size pixel
  std::map<int, std::vector<std::vector<cv::Point>>> contours;
  for (const auto& [neg_depth, k] : order) {
    (void)neg_depth;
    const cv::Mat mask = RasterizeVoxels(OccupiedBoundaryVoxels(*sets[k].mask, 0.5f), voxel_size_m, camera);
    if (mask.size() != bgr.size()) throw std::invalid_argument("RenderLabelOverlay: image size differs from camera " + camera.name);
    owner.setTo(cv::Scalar(k), mask);
    cv::findContours(mask, contours[k], cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  }
  cv::Mat owner_small;
  cv::resize(owner, owner_small, thumb_size, 0, 0, cv::INTER_NEAREST);
  for (int y = 0; y < thumb.rows; ++y) {
    cv::Vec3b* px = thumb.ptr<cv::Vec3b>(y);
    const int* o = owner_small.ptr<int>(y);
    for (int x = 0; x < thumb.cols; ++x) {
      if (o[x] == 0) continue;
      const cv::Scalar c = LabelColor(o[x]);
      for (int ch = 0; ch < 3; ++ch)
        px[x][ch] = cv::saturate_cast<uint8_t>((1 - alpha) * px[x][ch] + alpha * c[ch]);
    }
  }
  for (const auto& [neg_depth, k] : order) {
    (void)neg_depth;
    auto& cs = contours[k];
    for (auto& contour : cs)
      for (auto& p : contour) p = cv::Point(static_cast<int>(p.x * scale), static_cast<int>(p.y * scale));
    cv::drawContours(thumb, cs, -1, LabelColor(k), 1, cv::LINE_AA);
  }
  return thumb;
}

cv::Mat RenderLabelOverlaySheet(const std::vector<ReportFrame>& frames, const std::vector<Camera>& cameras,
                                const ContactSheetOptions& sheet, double alpha) {
  std::vector<cv::Mat> thumbs;
  std::vector<std::string> captions;
  std::set<int> labels;
  for (const ReportFrame& f : frames) {
    if (!f.label) continue;
    for (int k : LabelsInGrid(*f.label)) labels.insert(k);
    for (size_t v = 0; v < cameras.size() && v < f.images.size(); ++v) {
      if (f.images[v].empty()) continue;
      thumbs.push_back(RenderLabelOverlay(f.images[v], *f.label, cameras[v], sheet.thumbnail_width, alpha));
      captions.push_back("frame " + std::to_string(f.frame) + "  " + cameras[v].name);
    }
  }
  if (thumbs.empty()) return {};
  const cv::Mat tiles = TileCells(thumbs, captions, sheet);
  // Legend strip: a swatch and the name of every label present.
  constexpr int kStrip = 28;
  cv::Mat out(tiles.rows + kStrip, tiles.cols, CV_8UC3, cv::Scalar(32, 32, 32));
  tiles.copyTo(out(cv::Rect(0, kStrip, tiles.cols, tiles.rows)));
  int x = 8;
  DrawText(out, "labels:", {x, 19}, 0.5, cv::Scalar(235, 235, 235));
  x += 70;
  for (int k : labels) {
    if (x + 60 > out.cols) break;
    cv::rectangle(out, cv::Rect(x, 8, 14, 14), LabelColor(k), cv::FILLED);
    DrawText(out, LabelName(k), {x + 18, 20}, 0.5, cv::Scalar(235, 235, 235));
    x += 60;
  }
  if (labels.empty()) DrawText(out, "none (no voxel has a label)", {x, 19}, 0.5, cv::Scalar(235, 235, 235));
  return out;
}

}  // namespace obscura
