// SPDX-License-Identifier: Apache-2.0
/// @file randomize.cc
/// @brief RandomizeSpec: redraws clothing, imaging chain, lighting, layout and people of a preset.
///
/// Every draw comes from one generator in a fixed order (lighting, imaging, cameras, occluders,
/// people), so the scene is a pure function of (base spec, seed).
#include "obscura/synth/randomize.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "obscura/core/error.h"
#include "hsv_color.h"

namespace obscura::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

class Draw {
 public:
  explicit Draw(unsigned seed) : rng_(seed * 2654435761u ^ 0x2545f491u) {}
  double U(double a, double b) { return a + (b - a) * unit_(rng_); }
  bool Coin(double p) { return unit_(rng_) < p; }
  int Int(int a, int b) { return a + std::min(b - a, static_cast<int>(unit_(rng_) * (b - a + 1))); }

 private:
  std::mt19937 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
};


void RandomizeLight(Draw& d, double extent_m, LightSpec* l) {
  l->sun_azimuth_deg = d.U(0, 360);
  l->sun_elevation_deg = d.U(22, 65);
  l->sun_intensity = d.U(1.2, 2.0);
  l->ambient = d.U(0.3, 0.6);
  l->azimuth_drift_deg_per_s = d.U(-1.2, 1.2);
  l->intensity_drift = d.U(0.0, 0.15);
  l->intensity_period_s = d.U(10, 40);
  const bool cloudy = d.Coin(0.5);
  const double depth = d.U(0.3, 0.75);
  l->clouds = cloudy ? depth : 0.0;
  l->cloud_size_m = d.U(0.5, 2.0) * std::max(4.0, 0.5 * extent_m);
  l->cloud_speed_mps = d.U(1.0, 5.0);
  l->cloud_heading_deg = d.U(0, 360);
}

void RandomizeImaging(Draw& d, ImagingSpec* im) {
  im->gain_jitter = 0.15;
  im->gamma_jitter = 0.10;  // per-camera gamma x [0.9, 1.1]
  im->exposure = d.U(0.65, 0.95);
  im->blur_sigma_px = d.U(0.4, 1.0);
  im->noise_sigma = d.U(1.5, 4.0);
  const bool jpeg = d.Coin(0.5);
  const int quality = d.Int(55, 90);
  im->jpeg_quality = jpeg ? quality : 0;
  im->k1 = im->k2 = 0.0;  // per camera below
  im->principal_jitter_px = 3.0;
  im->wb_drift = d.U(0.02, 0.08);
  im->wb_drift_period_s = d.U(3, 10);
  const bool vignette = d.Coin(0.7);
  const double amount = d.U(0.1, 0.4);
  im->vignetting = vignette ? amount : 0.0;
  im->black_level = d.U(0.0, 12.0);  // each camera draws its own in [0, this]
}

void RandomizeCameras(Draw& d, const VolumeSpec& vol, std::vector<CameraSpec>* cams) {
  const Eigen::Vector2d c = 0.5 * (vol.min_m + vol.max_m).head<2>();
  const Eigen::Vector3d ex = vol.max_m - vol.min_m;
  const double spacing = 2 * kPi / std::max<size_t>(cams->size(), 3);
  for (CameraSpec& cam : *cams) {
    const Eigen::Vector2d rel = cam.position_m.head<2>() - c;
    const double az = std::atan2(rel.y(), rel.x()) + d.U(-0.25, 0.25) * spacing;
    const double r = rel.norm() * d.U(0.88, 1.2);
    cam.position_m = Eigen::Vector3d(c.x() + r * std::cos(az), c.y() + r * std::sin(az),
                                     std::max(1.2, cam.position_m.z() * d.U(0.8, 1.2)));
    cam.target_m += Eigen::Vector3d(d.U(-0.08, 0.08) * ex.x(), d.U(-0.08, 0.08) * ex.y(), d.U(-0.15, 0.15));
    cam.hfov_deg *= d.U(0.92, 1.08);
    cam.roll_deg = d.U(-5, 5);
    const bool distorted = d.Coin(1.0 / 3.0);
    const double k1 = d.U(-0.2, -0.05), k2 = d.U(0.0, 0.04);
    cam.k1 = distorted ? k1 : 0.0;
    cam.k2 = distorted ? k2 : 0.0;
  }
}

Eigen::Vector3d Turn(const Eigen::Vector3d& p, const Eigen::Vector2d& pivot, double yaw, const Eigen::Vector2d& shift) {
  const Eigen::Vector2d q = Eigen::Rotation2Dd(yaw) * (p.head<2>() - pivot) + pivot + shift;
  return {q.x(), q.y(), p.z()};
}

// Rigid motion of a union about its centre: turned by yaw about +z, then shifted.
void MoveOccluder(Draw& d, const Eigen::Vector3d& ex, OccluderSpec* o) {
  Aabb box;
  for (const auto& p : o->parts) box.Extend(p.Bounds());
  const Eigen::Vector2d pivot = 0.5 * (box.min_m + box.max_m).head<2>();
  const double yaw = d.U(-35, 35) * kDeg;
  const Eigen::Vector2d shift(d.U(-0.08, 0.08) * ex.x(), d.U(-0.08, 0.08) * ex.y());
  for (Primitive& p : o->parts) {
    p.a_m = Turn(p.a_m, pivot, yaw, shift);
    if (p.type == Primitive::Type::kCapsule) p.b_m = Turn(p.b_m, pivot, yaw, shift);
    if (p.type == Primitive::Type::kCylinder) p.b_m.head<2>() = p.a_m.head<2>();
    if (p.type == Primitive::Type::kBox) p.yaw_rad += yaw;
  }
  const bool ground_like = d.Coin(0.3);
  const Eigen::Vector3d ground(0.46, 0.43, 0.38);
  const double tone = d.U(0.8, 1.15);
  Eigen::Vector3d jitter(d.U(0.85, 1.15), d.U(0.85, 1.15), d.U(0.85, 1.15));
  o->albedo = ground_like ? Eigen::Vector3d(tone * ground) : Eigen::Vector3d(o->albedo.cwiseProduct(jitter));
  o->albedo = o->albedo.cwiseMax(0.03).cwiseMin(0.9);
}

// Clothing: achromatic (30 %), background-like (20 %: paving or an occluder's colour), else chromatic.
void DressPerson(Draw& d, const std::vector<OccluderSpec>& occluders, PersonSpec* p) {
  const double kind = d.U(0, 1);
  const double grey = d.U(0.06, 0.5), dark = d.U(0.015, 0.08);
  const double h = d.U(0, 1), s = d.U(0.3, 0.9), v = d.U(0.35, 0.95);
  const double th = d.U(0, 1), ts = d.U(0.1, 0.6), tv = d.U(0.15, 0.55);
  const double tone = d.U(0.7, 1.15);
  const int which = d.Int(0, static_cast<int>(occluders.size()));
  if (kind < 0.3) {
    p->shirt = Eigen::Vector3d::Constant(grey);
    p->trousers = Eigen::Vector3d::Constant(dark);
  } else if (kind < 0.5) {
    const Eigen::Vector3d like = which < static_cast<int>(occluders.size()) ? occluders[which].albedo
                                                                             : Eigen::Vector3d(0.46, 0.43, 0.38);
    p->shirt = (tone * like).cwiseMin(0.9);
    p->trousers = (0.6 * tone * Eigen::Vector3d(0.46, 0.43, 0.38)).cwiseMin(0.9);
  } else {
    p->shirt = HsvToLinear(h, s, v);
    p->trousers = HsvToLinear(th, ts, tv);
  }
  p->height_m = d.U(1.55, 1.95);
}

double PathLength(const std::vector<Eigen::Vector2d>& path) {
  double len = 0;
  for (size_t k = 1; k < path.size(); ++k) len += (path[k] - path[k - 1]).norm();
  return len;
}

// Where the preset's people walk: the box of their waypoints, clipped to the volume shrunk by 0.4 m.
void PeopleRegion(const SynthSpec& base, Eigen::Vector2d* lo, Eigen::Vector2d* hi, bool* enter) {
  *lo = Eigen::Vector2d::Constant(1e300);
  *hi = Eigen::Vector2d::Constant(-1e300);
  *enter = false;
  const Eigen::Vector2d vlo = base.volume.min_m.head<2>().array() + 0.4, vhi = base.volume.max_m.head<2>().array() - 0.4;
  for (const auto& p : base.people) {
    if (p.distractor) continue;
    for (const auto& w : p.path_m) {
      *lo = lo->cwiseMin(w);
      *hi = hi->cwiseMax(w);
    }
    const Eigen::Vector2d& w0 = p.path_m.front();
    *enter |= (w0.array() < base.volume.min_m.head<2>().array()).any() || (w0.array() > base.volume.max_m.head<2>().array()).any();
  }
  if ((*lo).x() > (*hi).x()) { *lo = vlo; *hi = vhi; }
  *lo = lo->cwiseMax(vlo);
  *hi = hi->cwiseMin(vhi);
  for (int a = 0; a < 2; ++a)
    if ((*hi)[a] - (*lo)[a] < 0.5) { const double m = 0.5 * ((*hi)[a] + (*lo)[a]); (*lo)[a] = m - 0.25; (*hi)[a] = m + 0.25; }
}

// Does the walk from a to b pass within 0.3 m (in x, y) of an occluder part lower than 1.9 m?
bool HitsOccluder(const std::vector<OccluderSpec>& occluders, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int steps = 1 + static_cast<int>((b - a).norm() / 0.1);
  for (const auto& o : occluders)
    for (const auto& part : o.parts) {
      const Aabb box = part.Bounds();
      if (box.min_m.z() > 1.9) continue;
      for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / steps);
        if ((q.array() > box.min_m.head<2>().array() - 0.3).all() && (q.array() < box.max_m.head<2>().array() + 0.3).all())
          return true;
      }
    }
  return false;
}

PersonSpec RandomPerson(Draw& d, const SynthSpec& base, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                        bool may_enter, double duration_s) {
  PersonSpec p;
  DressPerson(d, base.occluders, &p);
  auto any_point = [&] { return Eigen::Vector2d(d.U(lo.x(), hi.x()), d.U(lo.y(), hi.y())); };
  // A waypoint reachable from `from` without walking through an occluder (30 tries, then any).
  auto point_from = [&](const Eigen::Vector2d* from) {
    Eigen::Vector2d q = any_point();
    for (int tries = 0; tries < 30; ++tries, q = any_point())
      if (!HitsOccluder(base.occluders, from ? *from : q, q)) break;
    return q;
  };
  auto point = [&] { return point_from(p.path_m.empty() ? nullptr : &p.path_m.back()); };
  const bool standing = d.Coin(0.12);
  const bool enters = may_enter && d.Coin(0.5);
  p.speed_mps = standing ? 0.0 : d.U(0.7, 1.5);
  p.start_s = d.Coin(0.3) ? d.U(0.0, 0.4 * duration_s) : 0.0;
  p.path_m = {point()};
  if (standing) return p;
  if (enters) {
    // Start 0.6 m outside the nearest side of the volume, level with the first waypoint.
    const Eigen::Vector2d w = p.path_m.front();
    const Eigen::Vector2d vlo = base.volume.min_m.head<2>(), vhi = base.volume.max_m.head<2>();
    const double gaps[4] = {w.x() - vlo.x(), vhi.x() - w.x(), w.y() - vlo.y(), vhi.y() - w.y()};
    const int side = static_cast<int>(std::min_element(gaps, gaps + 4) - gaps);
    Eigen::Vector2d start = w;
    if (side == 0) start.x() = vlo.x() - 0.6;
    if (side == 1) start.x() = vhi.x() + 0.6;
    if (side == 2) start.y() = vlo.y() - 0.6;
    if (side == 3) start.y() = vhi.y() + 0.6;
    p.path_m.insert(p.path_m.begin(), start);
  } else {
    p.loop = true;
  }
  // Enough waypoints for the whole sequence (a loop repeats; an open path must not end early).
  const int min_points = d.Int(3, 5);
  while (static_cast<int>(p.path_m.size()) < min_points || PathLength(p.path_m) < p.speed_mps * duration_s + 1.0)
    p.path_m.push_back(point());
  return p;
}

}  // namespace

SynthSpec RandomizeSpec(const SynthSpec& base, unsigned seed) {
  SynthSpec s = base;
  s.seed = seed;
  s.name = base.name + "-random-" + std::to_string(seed);
  s.source = base.source + " randomized with seed " + std::to_string(seed);
  Draw d(seed);
  const Eigen::Vector3d ex = base.volume.max_m - base.volume.min_m;
  const double duration_s = base.frames / base.fps;
  RandomizeLight(d, ex.head<2>().maxCoeff(), &s.light);
  RandomizeImaging(d, &s.imaging);
  RandomizeCameras(d, base.volume, &s.cameras);
  for (OccluderSpec& o : s.occluders) MoveOccluder(d, ex, &o);

  Eigen::Vector2d lo, hi;
  bool enter = false;
  PeopleRegion(base, &lo, &hi, &enter);
  int n0 = 0;
  s.people.clear();
  for (const auto& p : base.people) n0 += !p.distractor;
  const int n = std::max(1, n0 + d.Int(-1, 2));
  for (int i = 0; i < n; ++i) s.people.push_back(RandomPerson(d, s, lo, hi, enter, duration_s));
  for (const auto& p : base.people)
    if (p.distractor) {
      PersonSpec q = p;
      DressPerson(d, s.occluders, &q);
      s.people.push_back(q);
    }
  std::string error;
  if (!s.Check(&error)) throw InputError(s.source + ": " + error);
  return s;
}

void ScaleImages(SynthSpec* spec, double scale) {
  if (!(scale > 0)) throw UsageError("--image-scale must be > 0");
  for (CameraSpec& c : spec->cameras) {
    c.width = std::max(8, static_cast<int>(std::lround(c.width * scale)));
    c.height = std::max(8, static_cast<int>(std::lround(c.height * scale)));
  }
}

}  // namespace obscura::synth
