// SPDX-License-Identifier: Apache-2.0
/// @file renderer.cc
/// @brief Per-pixel ray casting with bounding-box culling, Lambertian shading and shadow rays.
#include "obscura/synth/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <limits>

#include "texture.h"

namespace obscura::synth {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kShadowOffsetM = 1e-3;  // shadow rays start this far off the surface

enum class HitKind { kSky, kFar, kGround, kOccluder, kBody };

struct Hit {
  HitKind kind = HitKind::kSky;
  double t = kInf;
  int index = -1;  // occluder or body index
  int part = -1;   // part / capsule index
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

Eigen::Vector3d InvDir(const Eigen::Vector3d& d) {
  auto inv = [](double v) { return v != 0.0 ? 1.0 / v : 1e300; };
  return {inv(d.x()), inv(d.y()), inv(d.z())};
}

// Nearest body along the ray within (0, t_max]; updates *hit.
bool NearestBody(const WorldScene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 const Eigen::Vector3d& inv, Hit* hit) {
  bool any = false;
  SurfaceHit h;
  for (size_t b = 0; b < s.bodies.size(); ++b) {
    const Body& body = s.bodies[b];
    if (!body.bounds.HitBy(o, inv, 0.0, hit->t)) continue;
    for (size_t c = 0; c < body.capsules.size(); ++c) {
      if (body.capsules[c].shape.Intersect(o, d, 0.0, hit->t, &h)) {
        hit->kind = HitKind::kBody;
        hit->t = h.t;
        hit->index = static_cast<int>(b);
        hit->part = static_cast<int>(c);
        hit->normal = h.normal_in_world;
        any = true;
      }
    }
  }
  return any;
}

Hit Nearest(const WorldScene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& inv) {
  Hit hit;
  // Far cylinder (seen from inside): the exit root of |o_xy + t d_xy| = R.
  const double qa = d.x() * d.x() + d.y() * d.y();
  if (qa > 1e-12) {
    const double qb = o.x() * d.x() + o.y() * d.y();
    const double qc = o.x() * o.x() + o.y() * o.y() - s.far_radius_m * s.far_radius_m;
    const double disc = qb * qb - qa * qc;
    if (disc >= 0) {
      const double t = (-qb + std::sqrt(disc)) / qa;
      const double z = o.z() + t * d.z();
      if (t > 0 && z >= 0 && z <= s.far_height_m) {
        hit.kind = HitKind::kFar;
        hit.t = t;
        hit.normal = -Eigen::Vector3d(o.x() + t * d.x(), o.y() + t * d.y(), 0).normalized();
      }
    }
  }
  if (d.z() < 0 && o.z() > 0) {
    const double t = -o.z() / d.z();
    if (t < hit.t) {
      hit.kind = HitKind::kGround;
      hit.t = t;
      hit.normal = Eigen::Vector3d::UnitZ();
    }
  }
  SurfaceHit h;
  for (size_t k = 0; k < s.occluders.size(); ++k) {
    const Occluder& occ = s.occluders[k];
    if (!occ.bounds.HitBy(o, inv, 0.0, hit.t)) continue;
    for (size_t p = 0; p < occ.parts.size(); ++p) {
      if (occ.parts[p].Intersect(o, d, 0.0, hit.t, &h)) {
        hit.kind = HitKind::kOccluder;
        hit.t = h.t;
        hit.index = static_cast<int>(k);
        hit.part = static_cast<int>(p);
        hit.normal = h.normal_in_world;
      }
    }
  }
  NearestBody(s, o, d, inv, &hit);
  return hit;
}

// Any occluder or body along the ray (shadow test).
bool Blocked(const WorldScene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d inv = InvDir(d);
  SurfaceHit h;
  for (const Occluder& occ : s.occluders) {
    if (!occ.bounds.HitBy(o, inv, 0.0, kInf)) continue;
    for (const Primitive& p : occ.parts)
      if (p.Intersect(o, d, 0.0, kInf, &h)) return true;
  }
  for (const Body& b : s.bodies) {
    if (!b.bounds.HitBy(o, inv, 0.0, kInf)) continue;
    for (const BodyCapsule& c : b.capsules)
      if (c.shape.Intersect(o, d, 0.0, kInf, &h)) return true;
  }
  return false;
}

Eigen::Vector3d BodyAlbedo(const Body& b, const BodyCapsule& c, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                           std::uint32_t seed) {
  const std::uint32_t s = seed ^ (static_cast<std::uint32_t>(b.label) * 0x9e3779b9U);
  switch (c.part) {
    case BodyPart::kHead: {
      const Eigen::Vector3d back(-b.heading.x(), -b.heading.y(), 0.0);
      if (n.z() > 0.35 || n.dot(back) > 0.3) return b.hair * (0.8 + 0.4 * texture::ValueNoise(p, 0.01, s));
      return b.skin;
    }
    case BodyPart::kNeck:
    case BodyPart::kForearm:
      return b.skin;
    case BodyPart::kTorso:
    case BodyPart::kShoulders:
    case BodyPart::kUpperArm: {
      // Striped shirt with woven grain: a texture that colour models can see but that is not flat.
      const double stripe = 0.5 + 0.5 * std::sin(p.z() * (2 * 3.14159265358979323846 / 0.07));
      return b.shirt * (0.8 + 0.3 * stripe) * (0.85 + 0.3 * texture::ValueNoise(p, 0.012, s));
    }
    case BodyPart::kHips:
    case BodyPart::kThigh:
    case BodyPart::kShin:
      return b.trousers * (0.8 + 0.4 * texture::ValueNoise(p, 0.015, s ^ 0x1234u));
    case BodyPart::kFoot:
      return Eigen::Vector3d(0.06, 0.05, 0.05);
  }
  return b.shirt;
}

// Cloud cover in [0, 1] over ground point (x, y): smoothstep of a value-noise field of cells of
// cloud_size_m that has drifted by cloud_offset_m (sharp enough to read as cloud edges).
double CloudCover(const Lighting& l, const Eigen::Vector3d& p, std::uint32_t seed) {
  const Eigen::Vector3d q(p.x() - l.cloud_offset_m.x(), p.y() - l.cloud_offset_m.y(), 0.0);
  const double n = texture::ValueNoise(q, l.cloud_size_m, seed ^ 0x5bd1e995U);
  const double t = std::clamp((n - 0.4) / 0.25, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

}  // namespace

Occluder MakeOccluder(const std::string& name, const std::vector<Primitive>& parts, const Eigen::Vector3d& albedo) {
  Occluder o;
  o.name = name;
  o.parts = parts;
  o.albedo = albedo;
  for (const auto& p : parts) o.bounds.Extend(p.Bounds());
  return o;
}

Body MakeBody(int label, const PersonPose& pose) {
  Body b;
  b.label = label;
  b.capsules = pose.capsules;
  b.bounds = pose.bounds;
  b.heading = pose.heading;
  return b;
}

CameraRays ComputeCameraRays(const Camera& camera) {
  CameraRays rays;
  rays.origin_in_world = camera.CenterInWorld();
  rays.width = camera.image_width;
  rays.height = camera.image_height;
  rays.direction_in_world.resize(static_cast<size_t>(rays.width) * rays.height);
  tbb::parallel_for(tbb::blocked_range<int>(0, rays.height), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v)
      for (int u = 0; u < rays.width; ++u)
        rays.direction_in_world[static_cast<size_t>(v) * rays.width + u] =
            camera.PixelRay(Eigen::Vector2d(u, v)).direction_in_world.cast<float>();
  });
  return rays;
}

StaticLayer ComputeStaticLayer(const CameraRays& rays, const WorldScene& s) {
  StaticLayer layer;
  const size_t n = static_cast<size_t>(rays.width) * rays.height;
  layer.t.resize(n);
  layer.albedo.resize(n);
  layer.normal.resize(n);
  layer.kind.resize(n);
  layer.occluder.resize(n);
  WorldScene statics = s;
  statics.bodies.clear();
  const Eigen::Vector3d o = rays.origin_in_world;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const Eigen::Vector3d d = rays.direction_in_world[i].cast<double>().normalized();
      const Hit hit = Nearest(statics, o, d, InvDir(d));
      const Eigen::Vector3d p = o + hit.t * d;
      Eigen::Vector3d albedo = Eigen::Vector3d::Zero();
      StaticLayer::Kind kind = StaticLayer::kSurface;
      switch (hit.kind) {
        case HitKind::kSky:
          kind = StaticLayer::kSky;
          break;
        case HitKind::kFar:
          kind = texture::Facade(std::atan2(p.y(), p.x()) + 3.14159265358979323846, p.z(), s.far_radius_m,
                                 s.far_height_m, s.texture_seed, &albedo)
                     ? StaticLayer::kFar
                     : StaticLayer::kSky;
          break;
        case HitKind::kGround:
          albedo = texture::Ground(p.x(), p.y(), s.ground_tile_m, s.texture_seed);
          break;
        case HitKind::kOccluder: {
          const Occluder& occ = s.occluders[hit.index];
          const std::uint32_t seed = s.texture_seed ^ (0x3c6ef372U * (hit.index + 1));
          albedo = occ.albedo * (0.8 + 0.3 * texture::ValueNoise(p, 0.09, seed)) *
                   (0.9 + 0.2 * texture::ValueNoise(p, 0.015, seed ^ 0xabcU));
          break;
        }
        case HitKind::kBody:
          break;
      }
      layer.kind[i] = kind;
      layer.occluder[i] = static_cast<std::int16_t>(hit.kind == HitKind::kOccluder ? hit.index : -1);
      if (kind == StaticLayer::kSky) {
        layer.t[i] = std::numeric_limits<float>::infinity();
        layer.albedo[i] = texture::Sky(d).cast<float>();
        layer.normal[i] = -d.cast<float>();
      } else {
        layer.t[i] = static_cast<float>(hit.t);
        layer.albedo[i] = albedo.cast<float>();
        layer.normal[i] = hit.normal.cast<float>();
      }
    }
  });
  return layer;
}

RenderedView RenderView(const CameraRays& rays, const WorldScene& s, const RenderOptions& opt) {
  const StaticLayer layer = ComputeStaticLayer(rays, s);
  RenderedView view = RenderView(rays, layer, s, opt);
  view.rays += layer.t.size();
  return view;
}

RenderedView RenderView(const CameraRays& rays, const StaticLayer& layer, const WorldScene& s, const RenderOptions& opt) {
  RenderedView out;
  const int w = rays.width, h = rays.height;
  if (opt.color) out.radiance_rgb.create(h, w, CV_32FC3);
  out.visible_label.create(h, w, CV_8UC1);
  out.silhouette_label.create(h, w, CV_8UC1);
  std::atomic<std::uint64_t> total_rays{0};
  const Eigen::Vector3d sun_color(1.0, 0.95, 0.86), sky_color(0.85, 0.93, 1.06);
  const Eigen::Vector3d o = rays.origin_in_world;
  const Eigen::Vector3d to_sun = s.light.to_sun;
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 4), [&](const tbb::blocked_range<int>& range) {
    std::uint64_t n_rays = 0;
    for (int v = range.begin(); v < range.end(); ++v) {
      auto* vis = out.visible_label.ptr<std::uint8_t>(v);
      auto* sil = out.silhouette_label.ptr<std::uint8_t>(v);
      float* rad = opt.color ? out.radiance_rgb.ptr<float>(v) : nullptr;
      for (int u = 0; u < w; ++u) {
        const size_t i = static_cast<size_t>(v) * w + u;
        const Eigen::Vector3d d = rays.direction_in_world[i].cast<double>().normalized();
        // One trace of the people along the ray gives both labels.
        Hit body;
        ++n_rays;
        const bool any_body = !s.bodies.empty() && NearestBody(s, o, d, InvDir(d), &body);
        const int sil_label = any_body ? s.bodies[body.index].label : 0;
        const bool body_visible = any_body && body.t < static_cast<double>(layer.t[i]);
        sil[u] = static_cast<std::uint8_t>(sil_label);
        vis[u] = static_cast<std::uint8_t>(body_visible ? sil_label : 0);
        if (!rad) continue;
        Eigen::Vector3d L;
        if (!body_visible && layer.kind[i] == StaticLayer::kSky) {
          L = layer.albedo[i].cast<double>();
        } else {
          Eigen::Vector3d albedo, normal, p;
          bool shadowed_by_anything = true;
          if (body_visible) {
            p = o + body.t * d;
            normal = body.normal;
            const Body& b = s.bodies[body.index];
            albedo = BodyAlbedo(b, b.capsules[body.part], p, normal, s.texture_seed);
          } else {
            p = o + static_cast<double>(layer.t[i]) * d;
            normal = layer.normal[i].cast<double>();
            albedo = layer.albedo[i].cast<double>();
            shadowed_by_anything = layer.kind[i] == StaticLayer::kSurface;  // facades are too far to shadow
          }
          const double ndotl = normal.dot(to_sun);
          double direct = 0.0;
          if (ndotl > 0.0) {
            direct = ndotl;
            if (opt.shadows && shadowed_by_anything) {
              ++n_rays;
              if (Blocked(s, p + kShadowOffsetM * normal, to_sun)) direct = 0.0;
            }
            if (s.light.clouds > 0 && direct > 0) direct *= 1.0 - s.light.clouds * CloudCover(s.light, p, s.texture_seed);
          }
          // Hemispherical ambient: surfaces facing up see more sky.
          const double sky_view = 0.65 + 0.35 * normal.z();
          L = albedo.cwiseProduct(s.light.ambient * sky_view * sky_color + s.light.sun_intensity * direct * sun_color);
        }
        rad[3 * u + 0] = static_cast<float>(L.x());
        rad[3 * u + 1] = static_cast<float>(L.y());
        rad[3 * u + 2] = static_cast<float>(L.z());
      }
    }
    total_rays += n_rays;
  });
  out.rays = total_rays;
  return out;
}

}  // namespace obscura::synth
