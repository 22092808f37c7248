// SPDX-License-Identifier: Apache-2.0
/// @file occluded_hull_test.cc
/// @brief The occluder-aware probabilistic hull (Sect. 3.1.6, view_occlusion.h) on an analytic
///        scene: a sphere partly hidden from some cameras by two box occluders. Without occlusion
///        information the hidden part is carved; with it, it stays. Sparse == dense with occlusion,
///        and no occlusion is exactly the plain hull.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "obscura/appearance/silhouette_sensor.h"
#include "obscura/core/error.h"
#include "obscura/volume/probabilistic_hull.h"
#include "volume/sphere_scene.h"

namespace obscura {
namespace {

using testing::ForEachVoxel;
using testing::MakeSphereScene;
using testing::SphereScene;

struct AlignedBox {
  Eigen::Vector3d lo, hi;
};

// Two occluders outside the volume, between cameras 0 (+x) / 2 (+y) and one half of the sphere.
std::vector<AlignedBox> Occluders() {
  return {{{1.2, -0.6, -0.6}, {1.4, 0.0, 0.6}}, {{-0.6, 1.2, -0.6}, {0.0, 1.4, 0.0}}};
}

// Ray parameter where the ray enters the box, or +inf.
double RayBoxEntry(const Ray& ray, const AlignedBox& box) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin_in_world[a], d = ray.direction_in_world[a];
    if (std::abs(d) < 1e-12) {
      if (o < box.lo[a] || o > box.hi[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (box.lo[a] - o) / d, tb = (box.hi[a] - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

struct OccludedScene {
  SphereScene s = MakeSphereScene();
  std::vector<cv::Mat> unoccluded_masks;  // the sphere alone
  std::vector<cv::Mat> masks;             // what the cameras see: occluders hide the sphere
  std::vector<ViewOcclusion> occlusion;   // front depth of the occluders, p_front where covered
};

// soft: one-pixel ramp at the sphere's rim (as RenderSphereMask).
OccludedScene MakeOccludedScene(float p_front, bool soft) {
  OccludedScene o;
  for (const Camera& cam : o.s.cameras) {
    cv::Mat full(cam.image_height, cam.image_width, CV_8UC1), seen(full.size(), CV_8UC1);
    ViewOcclusion occ{cv::Mat(full.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity())),
                      cv::Mat(full.size(), CV_32FC1, cv::Scalar(0.0f))};
    for (int v = 0; v < cam.image_height; ++v)
      for (int u = 0; u < cam.image_width; ++u) {
        const Ray ray = cam.PixelRay(Eigen::Vector2d(u, v));
        const Eigen::Vector3d oc = o.s.centre_in_world - ray.origin_in_world;
        const double t = oc.dot(ray.direction_in_world);
        const double dist = (oc - t * ray.direction_in_world).norm();
        double m = (t > 0 && dist < o.s.radius_m) ? 1.0 : 0.0;
        if (soft && t > 0) m = std::clamp(0.5 + (o.s.radius_m - dist) / (t / cam.K(0, 0)), 0.0, 1.0);
        double t_box = std::numeric_limits<double>::infinity();
        for (const AlignedBox& b : Occluders()) t_box = std::min(t_box, RayBoxEntry(ray, b));
        const uint8_t m8 = static_cast<uint8_t>(std::lround(255.0 * m));
        full.at<uint8_t>(v, u) = m8;
        // An occluder hides the sphere where the ray enters it before the sphere (a ray that misses
        // the sphere by less than its radius + 1 px counts the sphere's centre depth: the soft rim).
        const double t_sphere = dist < o.s.radius_m ? t - std::sqrt(o.s.radius_m * o.s.radius_m - dist * dist) : t;
        seen.at<uint8_t>(v, u) = t_box < t_sphere ? 0 : m8;
        if (std::isfinite(t_box)) {
          const double depth = t_box * ray.direction_in_world.dot(cam.cam_from_world_R.row(2).transpose());
          occ.front_depth_m.at<float>(v, u) = static_cast<float>(depth);
          occ.p_front.at<float>(v, u) = p_front;
        }
      }
    o.unoccluded_masks.push_back(full);
    o.masks.push_back(seen);
    o.occlusion.push_back(occ);
  }
  return o;
}

SilhouetteSensorOptions Consistent() {
  SilhouetteSensorOptions sensor;
  sensor.fusion = ViewFusion::kConsistent;
  return sensor;
}

std::vector<cv::Mat> Evidence(const std::vector<cv::Mat>& masks, const SilhouetteSensorOptions& sensor) {
  return testing::EvidenceFromMasks(masks, sensor);
}

// Per view, the mask value at the voxel centre's nearest pixel (-1: not seen).
std::vector<int> MaskValues(const OccludedScene& o, const std::vector<cv::Mat>& masks, const Eigen::Vector3i& ijk) {
  std::vector<int> out;
  for (size_t c = 0; c < o.s.cameras.size(); ++c) {
    Eigen::Vector2d px;
    if (!o.s.cameras[c].Project(o.s.volume.VoxelCenter(ijk), &px) || !o.s.cameras[c].InImage(px)) {
      out.push_back(-1);
      continue;
    }
    out.push_back(masks[c].at<uint8_t>(static_cast<int>(std::floor(px.y() + 0.5)), static_cast<int>(std::floor(px.x() + 0.5))));
  }
  return out;
}

TEST(OccludedHull, NoOcclusionIsExactlyThePlainHull) {
  const OccludedScene o = MakeOccludedScene(0.95f, /*soft=*/true);
  const auto ev = Evidence(o.masks, Consistent());
  HullOptions options;
  options.logit_offset = Consistent().PriorLogitOffset();
  const std::vector<ViewOcclusion> all_empty(o.s.cameras.size());
  for (bool dense : {false, true}) {
    options.dense = dense;
    const HullResult plain = ComputeProbabilisticHull(o.s.cameras, ev, o.s.volume, options);
    for (const auto& occlusion : {std::vector<ViewOcclusion>{}, all_empty}) {
      const HullResult r = ComputeProbabilisticHull(o.s.cameras, ev, o.s.volume, options, occlusion);
      EXPECT_EQ(r.stats.active_voxels, plain.stats.active_voxels);
      EXPECT_EQ(r.stats.leaf_nodes, plain.stats.leaf_nodes);
      auto a = plain.p_object->getConstAccessor();
      auto b = r.p_object->getConstAccessor();
      long differing = 0;
      ForEachVoxel(o.s.volume, [&](const Eigen::Vector3i& ijk) {
        const openvdb::Coord c(ijk.x(), ijk.y(), ijk.z());
        differing += a.getValue(c) != b.getValue(c) || a.isValueOn(c) != b.isValueOn(c);
      });
      EXPECT_EQ(differing, 0) << (dense ? "dense" : "sparse") << ", " << occlusion.size() << " entries";
    }
  }
}

TEST(OccludedHull, HiddenPartOfTheSphereIsKeptWithOcclusionAndCarvedWithout) {
  const OccludedScene o = MakeOccludedScene(0.95f, /*soft=*/false);
  const auto ev = Evidence(o.masks, Consistent());
  HullOptions options;  // uninformative prior, consistent fusion
  options.logit_offset = Consistent().PriorLogitOffset();
  for (bool dense : {false, true}) {
    options.dense = dense;
    const HullResult without = ComputeProbabilisticHull(o.s.cameras, ev, o.s.volume, options);
    const HullResult with = ComputeProbabilisticHull(o.s.cameras, ev, o.s.volume, options, o.occlusion);
    auto wo = without.p_object->getConstAccessor();
    auto wi = with.p_object->getConstAccessor();
    long hull = 0, hidden = 0, hidden_kept_without = 0, hull_lost_with = 0, visible_changed = 0;
    ForEachVoxel(o.s.volume, [&](const Eigen::Vector3i& ijk) {
      const std::vector<int> full = MaskValues(o, o.unoccluded_masks, ijk);
      const std::vector<int> seen = MaskValues(o, o.masks, ijk);
      const bool in_hull = std::all_of(full.begin(), full.end(), [](int m) { return m >= 128; });
      if (!in_hull) return;
      ++hull;
      const bool is_hidden = seen != full;  // some view's silhouette lost it to an occluder
      const openvdb::Coord c(ijk.x(), ijk.y(), ijk.z());
      if (is_hidden) {
        ++hidden;
        hidden_kept_without += wo.getValue(c) >= 0.5f;
      } else {
        visible_changed += std::abs(wo.getValue(c) - wi.getValue(c)) > 0.03f;
      }
      hull_lost_with += wi.getValue(c) < 0.5f;
    });
    const char* path = dense ? "dense" : "sparse";
    RecordProperty(std::string(path) + "_hidden", std::to_string(hidden) + " of " + std::to_string(hull));
    EXPECT_GT(hull, 15000) << path;
    EXPECT_GT(hidden, hull / 10) << path << ": the occluders must hide a real part of the sphere";
    EXPECT_EQ(hidden_kept_without, 0) << path << ": without occlusion the hidden part is carved";
    EXPECT_EQ(hull_lost_with, 0) << path << ": with occlusion the whole sphere hull stays";
    EXPECT_EQ(visible_changed, 0) << path << ": voxels no occluder hides keep their posterior";
  }
}

double SparseDenseIou(const HullResult& sparse, const HullResult& dense, const VolumeSpec& volume, double* max_dp) {
  auto a = sparse.p_object->getConstAccessor();
  auto b = dense.p_object->getConstAccessor();
  long inter = 0, uni = 0;
  *max_dp = 0;
  ForEachVoxel(volume, [&](const Eigen::Vector3i& ijk) {
    const openvdb::Coord c(ijk.x(), ijk.y(), ijk.z());
    const float pa = a.getValue(c), pb = b.getValue(c);
    *max_dp = std::max(*max_dp, static_cast<double>(std::abs(pa - pb)));
    inter += pa >= 0.5f && pb >= 0.5f;
    uni += pa >= 0.5f || pb >= 0.5f;
  });
  return uni ? static_cast<double>(inter) / uni : 1.0;
}

TEST(OccludedHull, SparseMatchesDenseWithUncertainOccluders) {
  for (const float p_front : {0.6f, 0.95f}) {
    for (const bool consistent : {true, false}) {
      const OccludedScene o = MakeOccludedScene(p_front, /*soft=*/true);
      const SilhouetteSensorOptions sensor = consistent ? Consistent() : SilhouetteSensorOptions();
      const auto ev = Evidence(o.masks, sensor);
      HullOptions options;
      options.logit_offset = sensor.PriorLogitOffset();
      if (!consistent) options.p_object_prior = 0.01;  // independent fusion: a hull-like prior
      const HullResult sparse = ComputeProbabilisticHull(o.s.cameras, ev, o.s.volume, options, o.occlusion);
      options.dense = true;
      const HullResult dense = ComputeProbabilisticHull(o.s.cameras, ev, o.s.volume, options, o.occlusion);
      double max_dp = 0;
      const double iou = SparseDenseIou(sparse, dense, o.s.volume, &max_dp);
      EXPECT_GE(iou, 0.99) << "p_front " << p_front << (consistent ? " consistent" : " independent");
      EXPECT_LE(max_dp, 0.05) << "p_front " << p_front << (consistent ? " consistent" : " independent");
      EXPECT_GT(sparse.p_object->activeVoxelCount(), 10000);
      EXPECT_LT(sparse.stats.leaf_nodes, dense.stats.leaf_nodes / 2) << "the sparse path must stay sparse";
    }
  }
}

TEST(OccludedHull, RejectsMalformedOcclusionNamingTheCamera) {
  const OccludedScene o = MakeOccludedScene(0.95f, false);
  const auto ev = Evidence(o.masks, Consistent());
  const HullOptions options;
  auto expect_error = [&](const std::vector<ViewOcclusion>& occ, const std::string& needle) {
    try {
      ComputeProbabilisticHull(o.s.cameras, ev, o.s.volume, options, occ);
      ADD_FAILURE() << "no InputError for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  std::vector<ViewOcclusion> too_few(o.occlusion.begin(), o.occlusion.begin() + 2);
  expect_error(too_few, "one per camera");
  std::vector<ViewOcclusion> small = o.occlusion;
  small[3].p_front = cv::Mat(10, 10, CV_32FC1, cv::Scalar(0));
  expect_error(small, "cam3");
  std::vector<ViewOcclusion> bad_p = o.occlusion;
  bad_p[1].p_front = bad_p[1].p_front.clone();
  bad_p[1].p_front.at<float>(5, 5) = 1.5f;
  expect_error(bad_p, "cam1");
  std::vector<ViewOcclusion> nan_depth = o.occlusion;
  nan_depth[2].front_depth_m = nan_depth[2].front_depth_m.clone();
  nan_depth[2].front_depth_m.at<float>(7, 3) = std::numeric_limits<float>::quiet_NaN();
  expect_error(nan_depth, "cam2");
}

}  // namespace
}  // namespace obscura
