// SPDX-License-Identifier: Apache-2.0
/// @file frontier.cc
/// @brief Frontier samples (tangent planes through the other camera centres) and their terms.
#include "obscura/calibration/frontier.h"

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace obscura::calibration {
namespace {

/// The angle of the epipolar plane of (C_i, C_j) through each ray, about the baseline, measured from
/// the plane through `reference` (so that one blob's angles stay away from +-pi).
double EpipolarAngle(const Eigen::Vector3d& baseline, const Eigen::Vector3d& reference_perp, const Eigen::Vector3d& ray) {
  const Eigen::Vector3d v = ray - ray.dot(baseline) * baseline;
  return std::atan2(v.dot(baseline.cross(reference_perp)), v.dot(reference_perp));
}

/// min over z in [z0 - w, z0 + w] of d_j at depth z on the sample's ray; returns false if view j
/// never sees the window.
bool MinimiseAlongRay(const Camera& cam_i, const Camera& cam_j, const SilhouetteField& field_j, const ContourSample& s,
                      double z_rim, double window, double* z_best, double* value) {
  const Ray ray = cam_i.PixelRay(s.pixel);
  // Depth z along the unit ray direction: X = C + (z / cos) dir, cos = the direction's camera z.
  const double cos_axis = (cam_i.cam_from_world_R * ray.direction_in_world).z();
  auto at = [&](double z, double* d) {
    Eigen::Vector2d uv;
    return cam_j.Project(ray.origin_in_world + (z / cos_axis) * ray.direction_in_world, &uv) &&
           field_j.Sample(uv.x(), uv.y(), d);
  };
  double best = std::numeric_limits<double>::infinity(), zb = z_rim;
  const double step = 0.01;
  for (double z = z_rim - window; z <= z_rim + window; z += step) {
    double d;
    if (at(z, &d) && d < best) best = d, zb = z;
  }
  if (!std::isfinite(best)) return false;
  for (double z = zb - step; z <= zb + step; z += step / 10) {
    double d;
    if (at(z, &d) && d < best) best = d, zb = z;
  }
  *z_best = zb;
  *value = best;
  return true;
}

}  // namespace

bool FrontierOptions::Check(std::string* error) const {
  if (!(window_m > 0)) return *error = "window_m must be > 0", false;
  if (!(max_abs_px > 0)) return *error = "max_abs_px must be > 0", false;
  if (!(max_neighbour_px > 0)) return *error = "max_neighbour_px must be > 0", false;
  return true;
}

std::vector<FrontierTerm> FindFrontierTerms(const std::vector<Camera>& cameras, const std::vector<FrameSilhouettes>& frames,
                                            const std::vector<ContourSample>& samples, const VolumeSpec& volume,
                                            const RaySearchOptions& search, const FrontierOptions& options) {
  const int n = static_cast<int>(cameras.size());
  // Runs of samples of one contour (samples follow their contours in order).
  std::vector<std::pair<size_t, size_t>> runs;
  for (size_t s = 0; s < samples.size();) {
    size_t e = s + 1;
    while (e < samples.size() && samples[e].contour == samples[s].contour && samples[e].view == samples[s].view &&
           samples[e].frame_slot == samples[s].frame_slot)
      ++e;
    if (e - s >= 5) runs.emplace_back(s, e);
    s = e;
  }
  // Candidates: per contour and other view, the two extreme epipolar planes (outer tangents of the
  // blob from the epipole), located to a fraction of a sample by a parabola through the angles.
  std::vector<std::vector<FrontierTerm>> per_run(runs.size());
  tbb::parallel_for(size_t(0), runs.size(), [&](size_t r) {
    const auto [first, last] = runs[r];
    const Camera& cam_i = cameras[samples[first].view];
    const Eigen::Vector3d ci = cam_i.CenterInWorld();
    std::vector<Eigen::Vector3d> rays(last - first);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (size_t s = first; s < last; ++s) mean += rays[s - first] = cam_i.PixelRay(samples[s].pixel).direction_in_world;
    for (int j = 0; j < n; ++j) {
      if (j == samples[first].view) continue;
      const Eigen::Vector3d baseline = (cameras[j].CenterInWorld() - ci).normalized();
      Eigen::Vector3d reference = mean - mean.dot(baseline) * baseline;
      if (reference.norm() < 1e-9) continue;
      reference.normalize();
      std::vector<double> angle(rays.size());
      for (size_t k = 0; k < rays.size(); ++k) angle[k] = EpipolarAngle(baseline, reference, rays[k]);
      const auto [lo, hi] = std::minmax_element(angle.begin(), angle.end());
      if (*hi - *lo > 2.0) continue;  // the epipole is inside or next to the blob: no outer tangents
      for (const auto extreme : {lo, hi}) {
        const size_t k = static_cast<size_t>(extreme - angle.begin());
        const size_t km = (k + angle.size() - 1) % angle.size(), kp = (k + 1) % angle.size();
        const ContourSample &a = samples[first + km], &c = samples[first + k], &b = samples[first + kp];
        // A contour cut by the border (samples skipped there) does not bracket its extreme.
        if ((a.pixel - c.pixel).norm() > options.max_neighbour_px || (b.pixel - c.pixel).norm() > options.max_neighbour_px)
          continue;
        const double denom = angle[km] - 2.0 * angle[k] + angle[kp];
        const double offset = std::abs(denom) > 1e-15 ? std::clamp(0.5 * (angle[km] - angle[kp]) / denom, -0.5, 0.5) : 0.0;
        FrontierTerm term;
        term.sample = static_cast<int>(first + k);
        term.other_view = j;
        term.pixel = offset >= 0 ? Eigen::Vector2d(c.pixel + offset * (b.pixel - c.pixel))
                                 : Eigen::Vector2d(c.pixel - offset * (a.pixel - c.pixel));
        per_run[r].push_back(term);
      }
    }
  });
  std::vector<FrontierTerm> candidates;
  for (const auto& v : per_run) candidates.insert(candidates.end(), v.begin(), v.end());
  // Rim point and the minimum of d_j around it.
  std::vector<char> keep(candidates.size(), 0);
  tbb::parallel_for(size_t(0), candidates.size(), [&](size_t k) {
    FrontierTerm& t = candidates[k];
    ContourSample s = samples[t.sample];
    s.pixel = t.pixel;
    const FrameSilhouettes& frame = frames[s.frame_slot];
    const RaySearchResult rim = SearchRimPoint(cameras, frame, s, volume, search);
    if (!rim.found) return;
    const double z_rim = cameras[s.view].PointInCamera(rim.point_in_world).z();
    double z, value;
    if (!MinimiseAlongRay(cameras[s.view], cameras[t.other_view], frame.fields[t.other_view], s, z_rim,
                          options.window_m, &z, &value))
      return;
    if (std::abs(value) > options.max_abs_px || !(z > 0.05)) return;
    t.depth = z;
    t.value_px = value;
    keep[k] = 1;
  });
  std::vector<FrontierTerm> out;
  for (size_t k = 0; k < candidates.size(); ++k)
    if (keep[k]) out.push_back(candidates[k]);
  return out;
}

}  // namespace obscura::calibration
