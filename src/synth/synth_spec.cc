// SPDX-License-Identifier: Apache-2.0
/// @file synth_spec.cc
/// @brief Strict parser of the synth spec YAML (docs/synth.md) and validity checks.
///
/// Every map is checked against its known keys so that a typo is an error, not a silently
/// ignored default. Errors are InputError("<source>: key '<path>': <what>").
#include "obscura/synth/synth_spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "obscura/core/error.h"

namespace obscura::synth {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

class SpecParser {
 public:
  explicit SpecParser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(source_ + ": key '" + key + "': " + what);
  }

  void Keys(const YAML::Node& map, const std::string& where, const std::set<std::string>& known) const {
    if (!map.IsMap()) Fail(where, "expected a map");
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (!known.count(key)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        Fail(where.empty() ? key : where + "." + key, "unknown key (known: " + list + ")");
      }
    }
  }

  double Num(const YAML::Node& n, const std::string& key) const {
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, "expected a number");
    }
    if (!std::isfinite(v)) Fail(key, "expected a finite number");
    return v;
  }
  int Int(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<int>();
    } catch (const YAML::Exception&) {
      Fail(key, "expected an integer");
    }
  }
  bool Bool(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(key, "expected true or false");
    }
  }
  std::string Str(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Fail(key, "expected a string");
    return n.as<std::string>();
  }
  Eigen::VectorXd Vec(const YAML::Node& n, const std::string& key, int size) const {
    if (!n.IsSequence() || static_cast<int>(n.size()) != size)
      Fail(key, "expected a list of " + std::to_string(size) + " numbers");
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = Num(n[i], key);
    return v;
  }
  Eigen::Vector3d Vec3(const YAML::Node& n, const std::string& key) const { return Vec(n, key, 3); }
  Eigen::Vector2d Vec2(const YAML::Node& n, const std::string& key) const { return Vec(n, key, 2); }

  // Optional field helpers: assign only when present.
  void Opt(const YAML::Node& m, const char* k, const std::string& where, double* out) const {
    if (m[k]) *out = Num(m[k], Path(where, k));
  }
  void Opt(const YAML::Node& m, const char* k, const std::string& where, int* out) const {
    if (m[k]) *out = Int(m[k], Path(where, k));
  }
  void Opt(const YAML::Node& m, const char* k, const std::string& where, bool* out) const {
    if (m[k]) *out = Bool(m[k], Path(where, k));
  }
  static std::string Path(const std::string& where, const std::string& k) {
    return where.empty() ? k : where + "." + k;
  }

  Primitive Part(const YAML::Node& n, const std::string& where) const {
    if (!n.IsMap() || !n["type"]) Fail(where, "expected a map with 'type' (cylinder, box, sphere, capsule)");
    const std::string type = Str(n["type"], where + ".type");
    if (type == "cylinder") {
      Keys(n, where, {"type", "center", "z", "radius"});
      if (!n["center"] || !n["z"] || !n["radius"]) Fail(where, "a cylinder needs center [x, y], z [min, max], radius");
      const Eigen::Vector2d c = Vec2(n["center"], where + ".center");
      const Eigen::Vector2d z = Vec2(n["z"], where + ".z");
      const double r = Num(n["radius"], where + ".radius");
      if (r <= 0 || z[1] <= z[0]) Fail(where, "expected radius > 0 and z max > z min");
      return Primitive::Cylinder(c.x(), c.y(), z[0], z[1], r);
    }
    if (type == "box") {
      Keys(n, where, {"type", "center", "size", "min", "max", "yaw_deg"});
      const double yaw = n["yaw_deg"] ? Num(n["yaw_deg"], where + ".yaw_deg") * kDegToRad : 0.0;
      Eigen::Vector3d center, half;
      if (n["min"] || n["max"]) {
        if (!n["min"] || !n["max"] || n["center"] || n["size"])
          Fail(where, "a box is given either by min and max or by center and size");
        const Eigen::Vector3d lo = Vec3(n["min"], where + ".min"), hi = Vec3(n["max"], where + ".max");
        center = 0.5 * (lo + hi);
        half = 0.5 * (hi - lo);
      } else {
        if (!n["center"] || !n["size"]) Fail(where, "a box needs center [x, y, z] and size [sx, sy, sz] (or min and max)");
        center = Vec3(n["center"], where + ".center");
        half = 0.5 * Vec3(n["size"], where + ".size");
      }
      if (half.minCoeff() <= 0) Fail(where, "expected a positive box size on every axis");
      return Primitive::Box(center, half, yaw);
    }
    if (type == "sphere") {
      Keys(n, where, {"type", "center", "radius"});
      if (!n["center"] || !n["radius"]) Fail(where, "a sphere needs center [x, y, z] and radius");
      const double r = Num(n["radius"], where + ".radius");
      if (r <= 0) Fail(where + ".radius", "expected > 0");
      return Primitive::Sphere(Vec3(n["center"], where + ".center"), r);
    }
    if (type == "capsule") {
      Keys(n, where, {"type", "a", "b", "radius"});
      if (!n["a"] || !n["b"] || !n["radius"]) Fail(where, "a capsule needs a, b ([x, y, z]) and radius");
      const double r = Num(n["radius"], where + ".radius");
      if (r <= 0) Fail(where + ".radius", "expected > 0");
      return Primitive::Capsule(Vec3(n["a"], where + ".a"), Vec3(n["b"], where + ".b"), r);
    }
    Fail(where + ".type", "unknown primitive '" + type + "' (expected cylinder, box, sphere, capsule)");
  }

  void Cameras(const YAML::Node& list, SynthSpec* spec) const {
    if (!list.IsSequence() || list.size() == 0) Fail("cameras", "expected a non-empty list");
    int index = 0;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = "cameras[" + std::to_string(i) + "]";
      const YAML::Node n = list[i];
      if (n.IsMap() && n["ring"]) {
        Keys(n, where, {"ring"});
        const YAML::Node r = n["ring"];
        const std::string w = where + ".ring";
        Keys(r, w, {"count", "radius", "z", "target", "start_deg", "arc_deg", "width", "height", "hfov_deg",
                    "center"});
        int count = 8;
        double radius = 6, z = 2.5, start = 0, arc = 360;
        CameraSpec proto;
        Opt(r, "count", w, &count);
        Opt(r, "radius", w, &radius);
        Opt(r, "z", w, &z);
        Opt(r, "start_deg", w, &start);
        Opt(r, "arc_deg", w, &arc);
        Opt(r, "width", w, &proto.width);
        Opt(r, "height", w, &proto.height);
        Opt(r, "hfov_deg", w, &proto.hfov_deg);
        Eigen::Vector2d center(0, 0);
        if (r["center"]) center = Vec2(r["center"], w + ".center");
        if (r["target"]) proto.target_m = Vec3(r["target"], w + ".target");
        if (count < 1 || radius <= 0 || arc <= 0 || arc > 360) Fail(w, "expected count >= 1, radius > 0, 0 < arc_deg <= 360");
        // A full ring spaces cameras by arc/count; a partial arc includes both ends.
        const double step = (arc >= 360.0 || count == 1) ? arc / count : arc / (count - 1);
        for (int c = 0; c < count; ++c) {
          CameraSpec cam = proto;
          const double a = (start + c * step) * kDegToRad;
          cam.position_m = Eigen::Vector3d(center.x() + radius * std::cos(a), center.y() + radius * std::sin(a), z);
          char name[32];
          std::snprintf(name, sizeof(name), "cam%02d", index++);
          cam.name = name;
          spec->cameras.push_back(cam);
        }
      } else {
        Keys(n, where, {"name", "position", "target", "width", "height", "hfov_deg", "roll_deg", "k1", "k2"});
        CameraSpec cam;
        if (!n["position"]) Fail(where, "expected position [x, y, z] (or a ring: {...})");
        cam.position_m = Vec3(n["position"], where + ".position");
        if (n["target"]) cam.target_m = Vec3(n["target"], where + ".target");
        Opt(n, "width", where, &cam.width);
        Opt(n, "height", where, &cam.height);
        Opt(n, "hfov_deg", where, &cam.hfov_deg);
        Opt(n, "roll_deg", where, &cam.roll_deg);
        if (n["k1"]) cam.k1 = Num(n["k1"], Path(where, "k1"));
        if (n["k2"]) cam.k2 = Num(n["k2"], Path(where, "k2"));
        char name[32];
        std::snprintf(name, sizeof(name), "cam%02d", index++);
        cam.name = n["name"] ? Str(n["name"], where + ".name") : std::string(name);
        spec->cameras.push_back(cam);
      }
    }
  }

 private:
  std::string source_;
};

}  // namespace

bool LightSpec::Check(std::string* error) const {
  if (sun_elevation_deg <= 0 || sun_elevation_deg >= 90) { *error = "light.sun_elevation_deg must be in (0, 90)"; return false; }
  if (sun_intensity < 0 || ambient < 0) { *error = "light.sun_intensity and light.ambient must be >= 0"; return false; }
  if (intensity_drift < 0 || intensity_drift >= 1) { *error = "light.intensity_drift must be in [0, 1)"; return false; }
  if (intensity_period_s <= 0) { *error = "light.intensity_period_s must be > 0"; return false; }
  if (clouds < 0 || clouds > 1) { *error = "light.clouds must be in [0, 1]"; return false; }
  if (cloud_size_m <= 0 || cloud_speed_mps < 0) { *error = "light.cloud_size_m must be > 0 and cloud_speed_mps >= 0"; return false; }
  return true;
}

bool ImagingSpec::Check(std::string* error) const {
  if (gain_jitter < 0 || gain_jitter >= 1) { *error = "imaging.gain_jitter must be in [0, 1)"; return false; }
  if (gamma <= 0 || gamma_jitter < 0 || gamma_jitter >= 1) { *error = "imaging.gamma must be > 0 and gamma_jitter in [0, 1)"; return false; }
  if (exposure <= 0) { *error = "imaging.exposure must be > 0"; return false; }
  if (blur_sigma_px < 0 || noise_sigma < 0) { *error = "imaging.blur_sigma_px and noise_sigma must be >= 0"; return false; }
  if (jpeg_quality < 0 || jpeg_quality > 100) { *error = "imaging.jpeg_quality must be 0 (off) or 1..100"; return false; }
  if (principal_jitter_px < 0) { *error = "imaging.principal_jitter_px must be >= 0"; return false; }
  if (wb_drift < 0 || wb_drift >= 0.5 || wb_drift_period_s <= 0) { *error = "imaging.wb_drift must be in [0, 0.5) and wb_drift_period_s > 0"; return false; }
  if (vignetting < 0 || vignetting >= 1) { *error = "imaging.vignetting must be in [0, 1)"; return false; }
  if (black_level < 0 || black_level > 64) { *error = "imaging.black_level must be in [0, 64] levels"; return false; }
  return true;
}

bool SynthSpec::Check(std::string* error) const {
  auto fail = [&](const std::string& m) { *error = m; return false; };
  if (frames < 1) return fail("frames must be >= 1");
  if (background_frames < 1) return fail("background_frames must be >= 1");
  if (appearance_frames < 0) return fail("appearance_frames must be >= 0");
  if (fps <= 0) return fail("fps must be > 0");
  if ((volume.max_m - volume.min_m).minCoeff() <= 0) return fail("volume: max must exceed min on every axis");
  if (std::abs(volume.min_m.z()) > 1e-12) return fail("volume.min z must be 0 (the ground plane)");
  if (volume.voxel_size_m <= 0) return fail("voxel_size must be > 0");
  if (far_radius_m <= 0 || far_height_m <= 0 || ground_tile_m <= 0) return fail("far_background and ground_tile must be > 0");
  if (cameras.empty()) return fail("cameras: at least one camera is needed");
  std::set<std::string> names;
  for (const auto& c : cameras) {
    if (!names.insert(c.name).second) return fail("cameras: name '" + c.name + "' is used twice");
    if (c.width < 8 || c.height < 8 || c.width > 16384 || c.height > 16384) return fail("camera " + c.name + ": image size must be 8..16384");
    if (c.hfov_deg <= 1 || c.hfov_deg >= 170) return fail("camera " + c.name + ": hfov_deg must be in (1, 170)");
    const Eigen::Vector3d f = c.target_m - c.position_m;
    if (f.norm() < 1e-6 || f.normalized().head<2>().norm() < 1e-3) return fail("camera " + c.name + ": must not look straight up or down or at itself");
    if (c.position_m.head<2>().norm() >= far_radius_m) return fail("camera " + c.name + ": must be inside the far background radius");
  }
  if (people.size() > 250) return fail("people: at most 250 (8-bit labels)");
  for (size_t i = 0; i < people.size(); ++i) {
    const auto& p = people[i];
    if (p.path_m.empty()) return fail("people[" + std::to_string(i) + "].path must have at least one waypoint");
    if (p.speed_mps < 0 || (p.height_m != 0 && (p.height_m < 0.5 || p.height_m > 2.5)))
      return fail("people[" + std::to_string(i) + "]: speed must be >= 0 and height 0 (random) or in [0.5, 2.5] m");
  }
  for (const auto& o : occluders)
    if (o.parts.empty()) return fail("occluder " + o.name + " has no parts");
  return light.Check(error) && imaging.Check(error);
}

SynthSpec ParseSynthSpec(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": malformed YAML: " + e.what());
  }
  SpecParser p(source);
  p.Keys(root, "", {"name", "seed", "frames", "background_frames", "appearance_frames", "fps", "volume",
                    "voxel_size", "far_background", "ground_tile", "cameras", "light", "imaging",
                    "occluders", "people"});
  SynthSpec s;
  s.source = source;
  if (root["name"]) s.name = p.Str(root["name"], "name");
  if (root["seed"]) {
    const int seed = p.Int(root["seed"], "seed");
    if (seed < 0) p.Fail("seed", "expected an integer >= 0");
    s.seed = static_cast<unsigned>(seed);
  }
  p.Opt(root, "frames", "", &s.frames);
  p.Opt(root, "background_frames", "", &s.background_frames);
  p.Opt(root, "appearance_frames", "", &s.appearance_frames);
  p.Opt(root, "fps", "", &s.fps);
  if (!root["volume"]) p.Fail("volume", "missing: expected {min: [x, y, 0], max: [x, y, z]}");
  p.Keys(root["volume"], "volume", {"min", "max"});
  if (!root["volume"]["min"] || !root["volume"]["max"]) p.Fail("volume", "expected min and max");
  s.volume.min_m = p.Vec3(root["volume"]["min"], "volume.min");
  s.volume.max_m = p.Vec3(root["volume"]["max"], "volume.max");
  p.Opt(root, "voxel_size", "", &s.volume.voxel_size_m);
  if (root["far_background"]) {
    p.Keys(root["far_background"], "far_background", {"radius", "height"});
    p.Opt(root["far_background"], "radius", "far_background", &s.far_radius_m);
    p.Opt(root["far_background"], "height", "far_background", &s.far_height_m);
  }
  p.Opt(root, "ground_tile", "", &s.ground_tile_m);
  if (!root["cameras"]) p.Fail("cameras", "missing: expected a list of cameras or rings");
  p.Cameras(root["cameras"], &s);
  if (root["light"]) {
    const YAML::Node l = root["light"];
    p.Keys(l, "light", {"sun_azimuth_deg", "sun_elevation_deg", "sun_intensity", "ambient",
                        "azimuth_drift_deg_per_s", "intensity_drift", "intensity_period_s", "clouds",
                        "cloud_size_m", "cloud_speed_mps", "cloud_heading_deg"});
    p.Opt(l, "sun_azimuth_deg", "light", &s.light.sun_azimuth_deg);
    p.Opt(l, "sun_elevation_deg", "light", &s.light.sun_elevation_deg);
    p.Opt(l, "sun_intensity", "light", &s.light.sun_intensity);
    p.Opt(l, "ambient", "light", &s.light.ambient);
    p.Opt(l, "azimuth_drift_deg_per_s", "light", &s.light.azimuth_drift_deg_per_s);
    p.Opt(l, "intensity_drift", "light", &s.light.intensity_drift);
    p.Opt(l, "intensity_period_s", "light", &s.light.intensity_period_s);
    p.Opt(l, "clouds", "light", &s.light.clouds);
    p.Opt(l, "cloud_size_m", "light", &s.light.cloud_size_m);
    p.Opt(l, "cloud_speed_mps", "light", &s.light.cloud_speed_mps);
    p.Opt(l, "cloud_heading_deg", "light", &s.light.cloud_heading_deg);
  }
  if (root["imaging"]) {
    const YAML::Node m = root["imaging"];
    p.Keys(m, "imaging", {"gain_jitter", "gamma", "gamma_jitter", "exposure", "blur_sigma_px", "noise_sigma",
                          "jpeg_quality", "k1", "k2", "principal_jitter_px", "wb_drift", "wb_drift_period_s",
                          "vignetting", "black_level"});
    p.Opt(m, "gain_jitter", "imaging", &s.imaging.gain_jitter);
    p.Opt(m, "gamma", "imaging", &s.imaging.gamma);
    p.Opt(m, "gamma_jitter", "imaging", &s.imaging.gamma_jitter);
    p.Opt(m, "exposure", "imaging", &s.imaging.exposure);
    p.Opt(m, "blur_sigma_px", "imaging", &s.imaging.blur_sigma_px);
    p.Opt(m, "noise_sigma", "imaging", &s.imaging.noise_sigma);
    p.Opt(m, "jpeg_quality", "imaging", &s.imaging.jpeg_quality);
    p.Opt(m, "k1", "imaging", &s.imaging.k1);
    p.Opt(m, "k2", "imaging", &s.imaging.k2);
    p.Opt(m, "principal_jitter_px", "imaging", &s.imaging.principal_jitter_px);
    p.Opt(m, "wb_drift", "imaging", &s.imaging.wb_drift);
    p.Opt(m, "wb_drift_period_s", "imaging", &s.imaging.wb_drift_period_s);
    p.Opt(m, "vignetting", "imaging", &s.imaging.vignetting);
    p.Opt(m, "black_level", "imaging", &s.imaging.black_level);
  }
  if (root["occluders"]) {
    const YAML::Node list = root["occluders"];
    if (!list.IsSequence()) p.Fail("occluders", "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = "occluders[" + std::to_string(i) + "]";
      p.Keys(list[i], where, {"name", "albedo", "parts"});
      OccluderSpec o;
      o.name = list[i]["name"] ? p.Str(list[i]["name"], where + ".name") : "occluder" + std::to_string(i);
      for (char c : o.name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-')
          p.Fail(where + ".name", "use letters, digits, '_' and '-' only (it names gt/meshes/<name>.ply)");
      if (list[i]["albedo"]) o.albedo = p.Vec3(list[i]["albedo"], where + ".albedo");
      if (!list[i]["parts"] || !list[i]["parts"].IsSequence() || list[i]["parts"].size() == 0)
        p.Fail(where + ".parts", "expected a non-empty list of primitives");
      for (size_t k = 0; k < list[i]["parts"].size(); ++k)
        o.parts.push_back(p.Part(list[i]["parts"][k], where + ".parts[" + std::to_string(k) + "]"));
      s.occluders.push_back(o);
    }
  }
  if (root["people"]) {
    const YAML::Node list = root["people"];
    if (!list.IsSequence()) p.Fail("people", "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = "people[" + std::to_string(i) + "]";
      const YAML::Node n = list[i];
      p.Keys(n, where, {"path", "circle", "loop", "speed", "start_s", "height", "shirt", "trousers", "distractor"});
      PersonSpec ps;
      if (n["circle"]) {
        // circle: {center: [x, y], radius: r, start_deg: 0, clockwise: false} -> a closed 32-gon.
        const std::string w = where + ".circle";
        if (n["path"]) p.Fail(where, "give either path or circle, not both");
        p.Keys(n["circle"], w, {"center", "radius", "start_deg", "clockwise"});
        if (!n["circle"]["center"] || !n["circle"]["radius"]) p.Fail(w, "expected center [x, y] and radius");
        const Eigen::Vector2d c = p.Vec2(n["circle"]["center"], w + ".center");
        const double r = p.Num(n["circle"]["radius"], w + ".radius");
        if (r <= 0) p.Fail(w + ".radius", "expected > 0");
        double start = 0;
        bool clockwise = false;
        p.Opt(n["circle"], "start_deg", w, &start);
        p.Opt(n["circle"], "clockwise", w, &clockwise);
        constexpr int kSides = 32;
        for (int k = 0; k < kSides; ++k) {
          const double a = start * kDegToRad + (clockwise ? -1 : 1) * 2.0 * 3.14159265358979323846 * k / kSides;
          ps.path_m.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
        }
        ps.loop = true;
      } else {
        if (!n["path"] || !n["path"].IsSequence() || n["path"].size() == 0)
          p.Fail(where + ".path", "expected a list of [x, y] waypoints (or circle: {...})");
        for (size_t k = 0; k < n["path"].size(); ++k) ps.path_m.push_back(p.Vec2(n["path"][k], where + ".path"));
      }
      p.Opt(n, "loop", where, &ps.loop);
      p.Opt(n, "speed", where, &ps.speed_mps);
      p.Opt(n, "start_s", where, &ps.start_s);
      p.Opt(n, "height", where, &ps.height_m);
      p.Opt(n, "distractor", where, &ps.distractor);
      if (n["shirt"]) ps.shirt = p.Vec3(n["shirt"], where + ".shirt");
      if (n["trousers"]) ps.trousers = p.Vec3(n["trousers"], where + ".trousers");
      s.people.push_back(ps);
    }
  }
  std::string error;
  if (!s.Check(&error)) throw InputError(source + ": " + error);
  return s;
}

SynthSpec LoadSynthSpec(const std::string& preset_or_path) {
  for (const auto& name : PresetNames())
    if (name == preset_or_path) return ParseSynthSpec(PresetYaml(name), "preset '" + name + "'");
  const std::filesystem::path path(preset_or_path);
  if (!std::filesystem::is_regular_file(path)) {
    std::string list;
    for (const auto& n : PresetNames()) list += (list.empty() ? "" : ", ") + n;
    throw InputError(preset_or_path + ": neither a preset (" + list + ") nor a spec YAML file");
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseSynthSpec(ss.str(), path.string());
}

}  // namespace obscura::synth
