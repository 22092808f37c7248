// SPDX-License-Identifier: Apache-2.0
/// @file appearance_learning.cc
/// @brief Unoccluded training pixels of a U blob, per-view GMMs, and re-identification score.
#include "obscura/multiobject/appearance_learning.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace obscura::multiobject {

bool AppearanceLearningOptions::Check(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(p_occluder > 0 && p_occluder <= 1)) return fail("appearance.p_occluder must be in (0, 1]");
  if (min_pixels_per_view < 1) return fail("appearance.min_pixels_per_view must be >= 1");
  if (!std::isfinite(reid_min_log_ratio)) return fail("appearance.reid_min_log_ratio must be finite");
  return gmm.Check(error);
}

std::vector<cv::Mat> CollectUnoccludedSamples(const std::vector<Camera>& cameras,
                                              const ActiveVoxels& active,
                                              const VoxelProjections& projections,
                                              const LabelComponent& component,
                                              const std::vector<DominantBuffer>& buffers,
                                              const std::vector<int>& object_labels,
                                              const std::vector<cv::Mat>& bgr,
                                              const std::vector<cv::Mat>& log_background,
                                              double log_uniform,
                                              const AppearanceLearningOptions& options,
                                              const std::vector<size_t>* occluder_voxels) {
  const int n = static_cast<int>(cameras.size());
  std::vector<cv::Mat> out(n);
  const float s = static_cast<float>(active.voxel_size_m);
  for (int i = 0; i < n; ++i) {
    const cv::Rect roi = projections.roi[i];
    if (roi.area() == 0) continue;
    // Nearest depth of the component per pixel of the roi (its projected mask).
    cv::Mat near(roi.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
    int box_u0 = std::numeric_limits<int>::max(), box_u1 = -1, box_v0 = box_u0, box_v1 = -1;  // its pixels
    for (size_t v : component.voxels) {
      const size_t idx = v * n + i;
      const float depth = projections.depth_m[idx];
      if (depth <= 0.f) continue;
      const Footprint f = VoxelFootprint(cameras[i], projections.uv[idx], depth, active.voxel_size_m);
      box_u0 = std::min(box_u0, f.u0), box_u1 = std::max(box_u1, f.u1);
      box_v0 = std::min(box_v0, f.v0), box_v1 = std::max(box_v1, f.v1);
      for (int y = f.v0; y <= f.v1; ++y)
        for (int x = f.u0; x <= f.u1; ++x) {
          float& d = near.at<float>(y - roi.y, x - roi.x);
          d = std::min(d, depth);
        }
    }
    // Nearest depth of the occluder voxels at the component's pixels.
    cv::Mat occluder_near;
    if (occluder_voxels != nullptr && !occluder_voxels->empty() && box_u1 >= 0) {
      occluder_near = cv::Mat(roi.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
      for (size_t v : *occluder_voxels) {
        const size_t idx = v * n + i;
        const float depth = projections.depth_m[idx];
        if (depth <= 0.f) continue;
        const Footprint f = VoxelFootprint(cameras[i], projections.uv[idx], depth, active.voxel_size_m);
        for (int y = std::max(f.v0, box_v0); y <= std::min(f.v1, box_v1); ++y)
          for (int x = std::max(f.u0, box_u0); x <= std::min(f.u1, box_u1); ++x) {
            float& d = occluder_near.at<float>(y - roi.y, x - roi.x);
            d = std::min(d, depth);
          }
      }
    }
    std::vector<cv::Vec3f> samples;
    if (box_u1 < 0) continue;
    for (int y = box_v0 - roi.y; y <= box_v1 - roi.y; ++y)
      for (int x = box_u0 - roi.x; x <= box_u1 - roi.x; ++x) {
        const float d = near.at<float>(y, x);
        if (!std::isfinite(d)) continue;
        const int gx = x + roi.x, gy = y + roi.y;
        if (log_background[i].at<float>(gy, gx) >= log_uniform) continue;  // background-like
        const DominantVoxel* dom = buffers[i].AtPixel(gy * cameras[i].image_width + gx);
        bool occluded = false;
        if (dom != nullptr)
          for (int k : object_labels) {
            const DominantVoxel& e = dom[k - 1];
            occluded |= e.p >= options.p_occluder && e.depth_m < d - s;
          }
        if (!occluder_near.empty()) occluded |= occluder_near.at<float>(y, x) < d - s;
        if (occluded) continue;
        const cv::Vec3b c = bgr[i].at<cv::Vec3b>(gy, gx);
        samples.emplace_back(c[0], c[1], c[2]);
      }
    if (!samples.empty()) out[i] = cv::Mat(static_cast<int>(samples.size()), 3, CV_32FC1, samples.data()).clone();
  }
  return out;
}

ComponentAppearance MeanColours(const std::vector<cv::Mat>& samples) {
  ComponentAppearance a;
  for (const cv::Mat& s : samples) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (int r = 0; r < s.rows; ++r) sum += Eigen::Vector3f(s.at<float>(r, 0), s.at<float>(r, 1), s.at<float>(r, 2));
    a.pixels.push_back(s.rows);
    a.mean_bgr.push_back(s.rows > 0 ? Eigen::Vector3f(sum / static_cast<float>(s.rows)) : Eigen::Vector3f::Zero());
  }
  return a;
}

std::vector<ColorGmm> TrainViewModels(const std::vector<cv::Mat>& samples,
                                      const std::vector<Camera>& cameras, int label,
                                      const AppearanceLearningOptions& options) {
  const int n = static_cast<int>(cameras.size());
  cv::Vec3d mean_all(128, 128, 128);
  {
    cv::Vec3d sum(0, 0, 0);
    double count = 0;
    for (const cv::Mat& s : samples)
      for (int r = 0; r < s.rows; ++r) {
        sum += cv::Vec3d(s.at<float>(r, 0), s.at<float>(r, 1), s.at<float>(r, 2));
        ++count;
      }
    if (count > 0) mean_all = sum * (1.0 / count);
  }
  std::vector<ColorGmm> models;
  for (int i = 0; i < n; ++i) {
    ColorGmmSource source;
    source.camera_name = cameras[i].name;
    source.label = label;
    source.training_source = "online (U component, Sect. 4.3)";
    source.options_summary = SummarizeColorGmmOptions(options.gmm);
    const int count = samples[i].empty() ? 0 : samples[i].rows;
    if (count < options.min_pixels_per_view) {
      const double var = 64.0 * 64.0;
      models.emplace_back(source, std::vector<double>{1.0}, std::vector<cv::Vec3d>{mean_all},
                          std::vector<cv::Matx33d>{cv::Matx33d(var, 0, 0, 0, var, 0, 0, 0, var)},
                          options.gmm.lut_bins);
      continue;
    }
    ColorGmmOptions o = options.gmm;
    o.components = std::max(1, std::min(o.components, count / std::max(1, o.min_samples_per_component)));
    models.push_back(ColorGmm::Train(samples[i], source, o));
  }
  return models;
}

double MeanLogRatioToUniform(const std::vector<ColorGmm>& models,
                             const std::vector<cv::Mat>& samples, double log_uniform) {
  double sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < samples.size() && i < models.size(); ++i)
    for (int r = 0; r < samples[i].rows; ++r) {
      const cv::Vec3d c(samples[i].at<float>(r, 0), samples[i].at<float>(r, 1), samples[i].at<float>(r, 2));
      sum += models[i].LogDensity(c) - log_uniform;
      ++count;
    }
  return count ? sum / count : -std::numeric_limits<double>::infinity();
}

}  // namespace obscura::multiobject
