// SPDX-License-Identifier: Apache-2.0
/// @file analytic_scene.cc
/// @brief Ray casting of vertical cylinders (side and top cap) from a ring of cameras.
#include "obscura/multiobject/analytic_scene.h"

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <random>

namespace obscura::multiobject {

std::vector<Camera> MakeRingCameras(int count, double ring_radius_m, double height_m,
                                    const Eigen::Vector3d& look_at, int width, int height,
                                    double focal_px) {
  std::vector<Camera> cams;
  for (int c = 0; c < count; ++c) {
    const double a = 2.0 * M_PI * c / count;
    const Eigen::Vector3d center(look_at.x() + ring_radius_m * std::cos(a),
                                 look_at.y() + ring_radius_m * std::sin(a), height_m);
    const Eigen::Vector3d z = (look_at - center).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Camera cam;
    cam.name = "cam" + std::to_string(c);
    cam.image_width = width;
    cam.image_height = height;
    cam.K << focal_px, 0, (width - 1) / 2.0, 0, focal_px, (height - 1) / 2.0, 0, 0, 1;
    cam.cam_from_world_R.row(0) = x.transpose();
    cam.cam_from_world_R.row(1) = y.transpose();
    cam.cam_from_world_R.row(2) = z.transpose();
    cam.cam_from_world_t = -cam.cam_from_world_R * center;
    cams.push_back(cam);
  }
  return cams;
}

namespace {
/// Nearest positive ray parameter of a hit with the cylinder (side or top), +inf if none.
double HitCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const AnalyticPerson& p) {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d oc = o.head<2>() - p.center_xy_m;
  const Eigen::Vector2d dd = d.head<2>();
  const double a = dd.squaredNorm(), b = 2 * oc.dot(dd), c = oc.squaredNorm() - p.radius_m * p.radius_m;
  const double disc = b * b - 4 * a * c;
  if (a > 1e-12 && disc >= 0) {
    const double sq = std::sqrt(disc);
    for (double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
      const double z = o.z() + t * d.z();
      if (t > 0 && z >= 0 && z <= p.height_m) best = std::min(best, t);
    }
  }
  if (std::abs(d.z()) > 1e-12) {
    const double t = (p.height_m - o.z()) / d.z();
    if (t > 0 && ((o + t * d).head<2>() - p.center_xy_m).norm() <= p.radius_m) best = std::min(best, t);
  }
  return best;
}
}  // namespace

AnalyticViews RenderAnalyticViews(const std::vector<Camera>& cameras,
                                  const std::vector<AnalyticPerson>& persons, double noise_sigma,
                                  uint64_t seed) {
  const int n = static_cast<int>(cameras.size());
  AnalyticViews out;
  out.bgr.resize(n);
  out.log_background.resize(n);
  out.visible_label.resize(n);
  const double sigma_b = std::max(noise_sigma, 4.0);
  const double log_norm = -3.0 * std::log(std::sqrt(2 * M_PI) * sigma_b);
  tbb::parallel_for(0, n, [&](int i) {
    const Camera& cam = cameras[i];
    const int W = cam.image_width, H = cam.image_height;
    std::mt19937_64 rng(seed * 1000003u + i);
    std::normal_distribution<double> noise(0.0, noise_sigma);
    cv::Mat img(H, W, CV_8UC3), logb(H, W, CV_32FC1), lab(H, W, CV_32SC1);
    const Eigen::Vector3d origin = cam.CenterInWorld();
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const Eigen::Vector3d dir = cam.PixelRay(Eigen::Vector2d(x, y)).direction_in_world;
        double best = std::numeric_limits<double>::infinity();
        int label = 0;
        cv::Vec3b colour;
        for (const AnalyticPerson& p : persons) {
          const double t = HitCylinder(origin, dir, p);
          if (t < best) {
            best = t;
            label = p.label;
            colour = p.bgr;
          }
        }
        const bool dark = (((x / 12) + (y / 12) + i) % 2) == 0;
        const cv::Vec3d mu = dark ? cv::Vec3d(95, 100, 105) : cv::Vec3d(150, 145, 140);
        const cv::Vec3d base = label ? cv::Vec3d(colour[0], colour[1], colour[2]) : mu;
        cv::Vec3b pix;
        double lb = log_norm;
        for (int c = 0; c < 3; ++c) {
          pix[c] = cv::saturate_cast<uint8_t>(base[c] + noise(rng));
          const double r = (pix[c] - mu[c]) / sigma_b;
          lb -= 0.5 * r * r;
        }
        img.at<cv::Vec3b>(y, x) = pix;
        logb.at<float>(y, x) = static_cast<float>(lb);
        lab.at<int>(y, x) = label;
      }
    out.bgr[i] = img;
    out.log_background[i] = logb;
    out.visible_label[i] = lab;
  });
  return out;
}

int TrueLabelAt(const std::vector<AnalyticPerson>& persons, const Eigen::Vector3d& p) {
  for (const AnalyticPerson& q : persons)
    if (q.Contains(p)) return q.label;
  return 0;
}

ColorGmm UniformColorModel(const cv::Vec3b& bgr, double sigma, int label, const std::string& camera) {
  ColorGmmSource source;
  source.camera_name = camera;
  source.label = label;
  source.training_source = "analytic";
  const double v = sigma * sigma;
  return ColorGmm(source, {1.0}, {cv::Vec3d(bgr[0], bgr[1], bgr[2])},
                  {cv::Matx33d(v, 0, 0, 0, v, 0, 0, 0, v)});
}

}  // namespace obscura::multiobject
