// SPDX-License-Identifier: Apache-2.0
/// @file contour_samples.cc
/// @brief Contour sampling and the rim-point search along a viewing ray (eq. C5).
#include "obscura/calibration/contour_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace obscura::calibration {

bool SampleOptions::Check(std::string* error) const {
  if (max_samples_per_view < 1) return *error = "max_samples_per_view must be >= 1", false;
  if (!(min_spacing_px > 0)) return *error = "min_spacing_px must be > 0", false;
  if (border_margin_px < 0) return *error = "border_margin_px must be >= 0", false;
  if (!(min_blob_area_px >= 0)) return *error = "min_blob_area_px must be >= 0", false;
  return true;
}

bool RaySearchOptions::Check(std::string* error) const {
  if (!(step_m > 0)) return *error = "step_m must be > 0", false;
  if (!(box_margin_m >= 0)) return *error = "box_margin_m must be >= 0", false;
  if (min_other_views < 1) return *error = "min_other_views must be >= 1", false;
  return true;
}

std::vector<ContourSample> SampleContours(const cv::Mat& mask, const SilhouetteField& field, int frame_slot,
                                          int view, const SampleOptions& options) {
  std::vector<std::vector<cv::Point>> contours;
  cv::Mat fg = mask > 0;
  cv::findContours(fg, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const int m = options.border_margin_px;
  auto usable = [&](const cv::Point& p) {
    return p.x >= m && p.y >= m && p.x < mask.cols - m && p.y < mask.rows - m;
  };
  double length = 0.0;
  std::vector<const std::vector<cv::Point>*> kept;
  for (const auto& contour : contours) {
    if (cv::contourArea(contour) < options.min_blob_area_px) continue;
    kept.push_back(&contour);
    for (const cv::Point& p : contour) length += usable(p) ? 1.0 : 0.0;
  }
  std::vector<ContourSample> samples;
  if (length <= 0) return samples;
  const double spacing = std::max(options.min_spacing_px, length / options.max_samples_per_view);
  double next = 0.5 * spacing, walked = 0.0;
  for (size_t k = 0; k < kept.size(); ++k) {
    const auto* contour = kept[k];
    for (const cv::Point& p : *contour) {
      if (!usable(p)) continue;
      walked += 1.0;
      if (walked < next) continue;
      next += spacing;
      // Move the foreground pixel centre onto the zero level of the field, along its gradient.
      const double u = p.x, v = p.y;
      const double d = field.SampleOr(u, v, 0.0);
      const double gx = 0.5 * (field.SampleOr(u + 1, v, d) - field.SampleOr(u - 1, v, d));
      const double gy = 0.5 * (field.SampleOr(u, v + 1, d) - field.SampleOr(u, v - 1, d));
      const double g2 = gx * gx + gy * gy;
      if (!(g2 > 1e-6)) continue;
      ContourSample s;
      s.frame_slot = frame_slot;
      s.view = view;
      s.contour = static_cast<int>(k);
      s.pixel = Eigen::Vector2d(u, v) - (d / g2) * Eigen::Vector2d(gx, gy);
      s.normal = Eigen::Vector2d(gx, gy) / std::sqrt(g2);
      if (static_cast<int>(samples.size()) >= options.max_samples_per_view) return samples;
      samples.push_back(s);
    }
  }
  return samples;
}

namespace {

/// Ray parameter interval inside the box (slab method); false if the ray misses it.
bool ClipToBox(const Ray& ray, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double* t0, double* t1) {
  *t0 = 0.05;
  *t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin_in_world[a], d = ray.direction_in_world[a];
    if (std::abs(d) < 1e-12) {
      if (o < lo[a] || o > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - o) / d, tb = (hi[a] - o) / d;
    if (ta > tb) std::swap(ta, tb);
    *t0 = std::max(*t0, ta);
    *t1 = std::min(*t1, tb);
  }
  return *t1 > *t0;
}

/// max_j d_j(pi_j(X)) over the other views that see X (eq. C5's inner term); +inf if fewer than
/// min_views see it.
double OthersValue(const std::vector<Camera>& cameras, const FrameSilhouettes& frame, int view,
                   const Eigen::Vector3d& X, int min_views) {
  double worst = -std::numeric_limits<double>::infinity();
  int seen = 0;
  for (size_t j = 0; j < cameras.size(); ++j) {
    if (static_cast<int>(j) == view) continue;
    Eigen::Vector2d uv;
    if (!cameras[j].Project(X, &uv)) continue;
    double d;
    if (!frame.fields[j].Sample(uv.x(), uv.y(), &d)) continue;
    ++seen;
    worst = std::max(worst, d);
  }
  return seen >= min_views ? worst : std::numeric_limits<double>::infinity();
}

}  // namespace

RaySearchResult SearchRimPoint(const std::vector<Camera>& cameras, const FrameSilhouettes& frame,
                               const ContourSample& sample, const VolumeSpec& volume,
                               const RaySearchOptions& options) {
  RaySearchResult result;
  const Camera& cam = cameras[sample.view];
  const Ray ray = cam.PixelRay(sample.pixel);
  // Grown sideways by box_margin_m (people about to enter, distractors outside the volume are
  // objects too), 0.1 m below the floor and 0.5 m above the top.
  const Eigen::Vector3d below(options.box_margin_m, options.box_margin_m, 0.1);
  const Eigen::Vector3d above(options.box_margin_m, options.box_margin_m, 0.5);
  double t0, t1;
  if (!ClipToBox(ray, volume.min_m - below, volume.max_m + above, &t0, &t1)) return result;
  const int n = static_cast<int>(std::ceil((t1 - t0) / options.step_m)) + 1;
  std::vector<double> value(n);
  for (int k = 0; k < n; ++k)
    value[k] = OthersValue(cameras, frame, sample.view, ray.origin_in_world + (t0 + k * options.step_m) * ray.direction_in_world,
                           options.min_other_views);
  // The global minimum if it is outside the others' hull; else the most grazing entry.
  int best = -1;
  for (int k = 0; k < n; ++k)
    if (std::isfinite(value[k]) && (best < 0 || value[k] < value[best])) best = k;
  if (best < 0) return result;
  if (value[best] <= 0.0) {
    int grazing = -1;
    for (int k = 0; k < n; ++k) {
      const bool local_min = (k == 0 || value[k] <= value[k - 1]) && (k == n - 1 || value[k] <= value[k + 1]);
      if (local_min && value[k] <= 0.0 && (grazing < 0 || value[k] > value[grazing])) grazing = k;
    }
    best = grazing;
  }
  // Refine the miss around the chosen step (a point inside the others' hull is already consistent).
  double best_t = t0 + best * options.step_m, best_value = value[best];
  for (int k = -8; k <= 8; ++k) {
    const double t = t0 + best * options.step_m + k * options.step_m / 8.0;
    if (t < t0 || t > t1) continue;
    const double f = OthersValue(cameras, frame, sample.view, ray.origin_in_world + t * ray.direction_in_world,
                                 options.min_other_views);
    if (best_value > 0.0 && f < best_value) {
      best_value = f;
      best_t = t;
    }
  }
  result.found = true;
  result.gap_px = std::max(0.0, best_value);
  result.point_in_world = ray.origin_in_world + best_t * ray.direction_in_world;
  return result;
}

}  // namespace obscura::calibration
