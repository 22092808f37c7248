// SPDX-License-Identifier: Apache-2.0
/// @file renderer_test.cc
/// @brief Rendered silhouettes against analytic projections, with and without lens distortion.
///
/// Oracle: the silhouette of a sphere (centre S, radius r) seen from camera centre C is the image
/// of its limb, the circle of tangency of the cone from C: centre C + (S - C)(1 - r^2/d^2),
/// radius r sqrt(1 - r^2/d^2), d = |S - C|. We sample it densely, project the samples with
/// Camera::Project (forward distortion, independent of the renderer's PixelRay inversion) and
/// require every pixel where the render and the polygon disagree to lie within 1 px of the
/// polygon's boundary.
#include "obscura/synth/renderer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "obscura/synth/camera_rig.h"

namespace obscura::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<Camera> Ring(double k1, double k2) {
  std::vector<Camera> cams;
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * kPi * i / 5 + 0.3;
    cams.push_back(MakeLookAtCamera("cam" + std::to_string(i), {4.0 * std::cos(a), 4.0 * std::sin(a), 1.8 + 0.2 * i},
                                    {0.1 * i, -0.1, 1.0}, 200, 150, 60.0 + 5 * i, {1.5, -2.0}, k1, k2));
  }
  return cams;
}

WorldScene SphereScene(const Eigen::Vector3d& center, double radius) {
  WorldScene s;
  Body b;
  b.label = 7;
  b.capsules.push_back({Primitive::Sphere(center, radius), BodyPart::kHead});
  b.bounds = b.capsules[0].shape.Bounds();
  s.bodies.push_back(b);
  return s;
}

std::vector<cv::Point2f> LimbPolygon(const Camera& cam, const Eigen::Vector3d& S, double r) {
  const Eigen::Vector3d C = cam.CenterInWorld();
  const Eigen::Vector3d axis = (S - C).normalized();
  const double d = (S - C).norm();
  const Eigen::Vector3d center = C + (S - C) * (1 - r * r / (d * d));
  const double rho = r * std::sqrt(1 - r * r / (d * d));
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  std::vector<cv::Point2f> poly;
  for (int k = 0; k < 1500; ++k) {  // chord error < 1e-3 px for limbs up to 100 px in radius
    const double t = 2 * kPi * k / 1500;
    const auto px = cam.Project(center + rho * (std::cos(t) * e1 + std::sin(t) * e2));
    EXPECT_TRUE(px.has_value());
    poly.emplace_back(static_cast<float>(px->x()), static_cast<float>(px->y()));
  }
  return poly;
}

void ExpectSilhouetteMatchesLimb(double k1, double k2) {
  const Eigen::Vector3d S(0.3, -0.2, 1.1);
  const double r = 0.45;
  const WorldScene scene = SphereScene(S, r);
  for (const Camera& cam : Ring(k1, k2)) {
    const RenderedView view = RenderView(ComputeCameraRays(cam), scene, {false, false});
    const std::vector<cv::Point2f> poly = LimbPolygon(cam, S, r);
    int inside = 0, mismatched = 0;
    double worst = 0;
    const cv::Rect box = cv::boundingRect(poly);
    for (int v = 0; v < cam.image_height; ++v)
      for (int u = 0; u < cam.image_width; ++u) {
        // Outside the polygon's bounding box (+2 px) the analytic answer is "outside".
        const bool near_box = u >= box.x - 2 && v >= box.y - 2 && u <= box.x + box.width + 2 && v <= box.y + box.height + 2;
        const bool analytic = near_box && cv::pointPolygonTest(poly, cv::Point2f(u, v), false) > 0;
        const bool rendered = view.silhouette_label.at<uchar>(v, u) == 7;
        EXPECT_EQ(view.visible_label.at<uchar>(v, u), view.silhouette_label.at<uchar>(v, u)) << "no occluder";
        inside += analytic;
        if (analytic != rendered) {
          ++mismatched;
          worst = std::max(worst, std::abs(cv::pointPolygonTest(poly, cv::Point2f(u, v), true)));
        }
      }
    EXPECT_GT(inside, 500) << cam.name << ": the sphere must be well inside the view";
    EXPECT_LE(worst, 1.0) << cam.name << " k1=" << k1 << ": a mismatch farther than 1 px from the limb";
    EXPECT_LT(mismatched, inside / 20) << cam.name;
  }
}

TEST(RenderView, SphereSilhouetteMatchesAnalyticLimbWithoutDistortion) { ExpectSilhouetteMatchesLimb(0.0, 0.0); }

TEST(RenderView, SphereSilhouetteMatchesAnalyticLimbWithBarrelDistortion) { ExpectSilhouetteMatchesLimb(-0.22, 0.05); }

TEST(RenderView, SphereSilhouetteMatchesAnalyticLimbWithPincushionDistortion) { ExpectSilhouetteMatchesLimb(0.15, 0.0); }

TEST(RenderView, OccluderHidesObjectInVisibleMaskButNotInSilhouette) {
  const Camera cam = MakeLookAtCamera("c", {4, 0, 1.0}, {0, 0, 1.0}, 120, 90, 50.0);
  WorldScene scene = SphereScene({0, 0, 1.0}, 0.4);
  // A thin wall between camera and sphere covering the sphere's lower half (z < 1).
  scene.occluders.push_back(MakeOccluder("wall", {Primitive::Box({2.0, 0, 0.5}, {0.05, 1.0, 0.5}, 0.0)}, {0.5, 0.5, 0.5}));
  const RenderedView view = RenderView(ComputeCameraRays(cam), scene);
  int upper_visible = 0, lower_visible = 0, lower_silhouette = 0;
  for (int v = 0; v < cam.image_height; ++v)
    for (int u = 0; u < cam.image_width; ++u) {
      const bool below = cam.PixelRay(Eigen::Vector2d(u, v)).direction_in_world.z() < 0;
      const int vis = view.visible_label.at<uchar>(v, u), sil = view.silhouette_label.at<uchar>(v, u);
      if (vis) EXPECT_EQ(vis, sil) << "visible pixels are a subset of the silhouette";
      if (below) { lower_visible += vis != 0; lower_silhouette += sil != 0; }
      else upper_visible += vis != 0;
    }
  EXPECT_GT(upper_visible, 100);
  EXPECT_EQ(lower_visible, 0) << "the wall hides the lower half";
  EXPECT_GT(lower_silhouette, 100) << "the true silhouette ignores occluders";
}

TEST(RenderView, SunShadowDarkensTheGroundBehindAnOccluder) {
  // Sun straight above (almost): the pillar's shadow is the disc under it; ground elsewhere is lit.
  const Camera cam = MakeLookAtCamera("c", {3, 0, 3}, {0, 0, 0}, 160, 120, 60.0);
  WorldScene scene;
  scene.light.to_sun = Eigen::Vector3d(0.0, 0.05, 1.0).normalized();
  scene.occluders.push_back(MakeOccluder("disc", {Primitive::Cylinder(0, 0, 1.0, 1.05, 0.5)}, {0.5, 0.5, 0.5}));
  const RenderedView view = RenderView(ComputeCameraRays(cam), scene);
  const Eigen::Vector3d o = cam.CenterInWorld();
  double shadow_sum = 0, lit_sum = 0;
  int shadow_n = 0, lit_n = 0;
  for (int v = 0; v < cam.image_height; ++v)
    for (int u = 0; u < cam.image_width; ++u) {
      const Eigen::Vector3d d = cam.PixelRay(Eigen::Vector2d(u, v)).direction_in_world;
      if (d.z() >= 0) continue;
      const Eigen::Vector3d g = o - o.z() / d.z() * d;  // ground point
      SurfaceHit h;
      if (scene.occluders[0].parts[0].Intersect(o, d, 0, 1e9, &h)) continue;  // pixel sees the disc
      const cv::Vec3f L = view.radiance_rgb.at<cv::Vec3f>(v, u);
      const double lum = L[0] + L[1] + L[2];
      const double r = g.head<2>().norm();
      if (r < 0.4) { shadow_sum += lum; ++shadow_n; }
      else if (r > 0.6 && r < 1.5) { lit_sum += lum; ++lit_n; }
    }
  ASSERT_GT(shadow_n, 20);
  ASSERT_GT(lit_n, 20);
  EXPECT_LT(shadow_sum / shadow_n, 0.5 * lit_sum / lit_n);
}

}  // namespace
}  // namespace obscura::synth
