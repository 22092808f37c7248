// SPDX-License-Identifier: Apache-2.0
/// @file generator.cc
/// @brief Dataset generation loop: cameras, background, frames, ground truth, appearance, summary.
#include "obscura/synth/generator.h"

#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <atomic>
#include <chrono>
#include <memory>
#include <cmath>
#include <ctime>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <sstream>

#include "obscura/core/atomic_file.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"
#include "obscura/core/options_error.h"
#include "obscura/core/progress.h"
#include "obscura/synth/camera_rig.h"
#include "obscura/synth/ground_truth.h"
#include "obscura/synth/image_formation.h"
#include "obscura/synth/renderer.h"
#include "obscura/synth/walker.h"
#include "hsv_color.h"
#include "texture.h"

namespace obscura::synth {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kThumbWidth = 320;

struct PersonLook {
  double height_m = 1.75;
  Eigen::Vector3d shirt, trousers, skin, hair;
};


std::string Frame6(int n) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06d", n);
  return buf;
}

void WritePng(const fs::path& path, const cv::Mat& image) {
  WriteImageAtomically(path, image, {cv::IMWRITE_PNG_COMPRESSION, 1});
}

Lighting LightAt(const LightSpec& l, double t) {
  Lighting out;
  const double az = (l.sun_azimuth_deg + l.azimuth_drift_deg_per_s * t) * kPi / 180.0;
  const double el = l.sun_elevation_deg * kPi / 180.0;
  out.to_sun = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  out.sun_intensity = l.sun_intensity * (1.0 + l.intensity_drift * std::sin(2 * kPi * t / l.intensity_period_s));
  out.ambient = l.ambient;
  out.clouds = l.clouds;
  out.cloud_size_m = l.cloud_size_m;
  const double heading = l.cloud_heading_deg * kPi / 180.0;
  out.cloud_offset_m = l.cloud_speed_mps * t * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  return out;
}

json Vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

json PrimitiveJson(const Primitive& p) {
  json j{{"type", p.TypeName()}};
  switch (p.type) {
    case Primitive::Type::kCylinder:
      j["center"] = Vec(p.a_m.head<2>());
      j["z"] = {p.a_m.z(), p.b_m.z()};
      j["radius"] = p.radius_m;
      break;
    case Primitive::Type::kBox:
      j["center"] = Vec(p.a_m);
      j["size"] = Vec(2.0 * p.half_size_m);
      j["yaw_deg"] = p.yaw_rad * 180.0 / kPi;
      break;
    case Primitive::Type::kSphere:
      j["center"] = Vec(p.a_m);
      j["radius"] = p.radius_m;
      break;
    case Primitive::Type::kCapsule:
      j["a"] = Vec(p.a_m);
      j["b"] = Vec(p.b_m);
      j["radius"] = p.radius_m;
      break;
  }
  return j;
}

const char* PartName(BodyPart p) {
  switch (p) {
    case BodyPart::kHead: return "head";
    case BodyPart::kNeck: return "neck";
    case BodyPart::kTorso: return "torso";
    case BodyPart::kShoulders: return "shoulders";
    case BodyPart::kHips: return "hips";
    case BodyPart::kUpperArm: return "upper_arm";
    case BodyPart::kForearm: return "forearm";
    case BodyPart::kThigh: return "thigh";
    case BodyPart::kShin: return "shin";
    case BodyPart::kFoot: return "foot";
  }
  return "?";
}

bool InsideVolume(const VolumeSpec& v, const Aabb& b) {
  return (b.min_m.array() >= v.min_m.array()).all() && (b.max_m.array() <= v.max_m.array()).all();
}

cv::Mat Thumb(const cv::Mat& bgr) {
  cv::Mat t;
  const double s = static_cast<double>(kThumbWidth) / bgr.cols;
  cv::resize(bgr, t, cv::Size(kThumbWidth, std::max(1, static_cast<int>(std::lround(bgr.rows * s)))), 0, 0, cv::INTER_AREA);
  return t;
}

cv::Vec3b LabelColor(int label) {
  if (label <= 0) return {0, 0, 0};
  const Eigen::Vector3d c = HsvToLinear(0.13 + 0.618034 * label, 0.9, 1.0).array().pow(1 / 2.2) * 255.0;
  return cv::Vec3b(static_cast<uchar>(c.z()), static_cast<uchar>(c.y()), static_cast<uchar>(c.x()));
}

// Masks drawn over a dimmed frame: visible label in colour, hidden silhouette parts hatched.
cv::Mat MaskOverlay(const cv::Mat& bgr, const cv::Mat& visible, const cv::Mat& silhouette) {
  cv::Mat out = bgr * 0.4;
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      const int vis = visible.at<uchar>(v, u), sil = silhouette.at<uchar>(v, u);
      if (vis) out.at<cv::Vec3b>(v, u) = LabelColor(vis);
      else if (sil && ((u + v) / 3) % 2 == 0) out.at<cv::Vec3b>(v, u) = LabelColor(sil) * 0.6;
    }
  return out;
}

}  // namespace

bool SynthOptions::Check(std::string* error) const {
  if (frames && *frames < 1) { *error = "--frames must be >= 1"; return false; }
  if (background_frames && *background_frames < 1) { *error = "--background-frames must be >= 1"; return false; }
  return true;
}

SynthSummary GenerateDataset(const SynthSpec& spec_in, const fs::path& out_dir, const SynthOptions& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  CheckOptions(opt, "synth");
  std::string error;
  SynthSpec spec = spec_in;
  if (opt.seed) spec.seed = *opt.seed;
  if (opt.frames) spec.frames = *opt.frames;
  if (opt.background_frames) spec.background_frames = *opt.background_frames;
  if (!spec.Check(&error)) throw InputError(spec.source + ": " + error);
  fs::create_directories(out_dir);

  // ---- Scene randomness, drawn in a fixed order from one generator. ----
  std::mt19937 rng(spec.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto sym = [&](double a) { return a * (2.0 * unit(rng) - 1.0); };
  const std::uint32_t texture_seed = rng();
  std::vector<Camera> cameras;
  std::vector<CameraResponse> responses;
  for (const CameraSpec& cs : spec.cameras) {
    CameraResponse r;
    for (int c = 0; c < 3; ++c) r.gain_rgb[c] = 1.0 + sym(spec.imaging.gain_jitter);
    r.gamma = spec.imaging.gamma * (1.0 + sym(spec.imaging.gamma_jitter));
    const Eigen::Vector2d pp(sym(spec.imaging.principal_jitter_px), sym(spec.imaging.principal_jitter_px));
    responses.push_back(r);
    cameras.push_back(MakeLookAtCamera(cs.name, cs.position_m, cs.target_m, cs.width, cs.height, cs.hfov_deg, pp,
                                       cs.k1.value_or(spec.imaging.k1), cs.k2.value_or(spec.imaging.k2), cs.roll_deg));
  }
  // White balance drift: its own generator, so that scenes without drift keep their bytes.
  if (spec.imaging.wb_drift > 0 || spec.imaging.black_level > 0) {
    std::mt19937 wb_rng(spec.seed ^ 0x77b1a5e3U);
    std::uniform_real_distribution<double> wb_unit(0.0, 1.0);
    for (CameraResponse& r : responses) {
      for (int c = 0; c < 3; ++c) {
        r.wb_phase_rad[c] = 2.0 * kPi * wb_unit(wb_rng);
        r.wb_period_s[c] = spec.imaging.wb_drift_period_s * (0.5 + wb_unit(wb_rng));
      }
      r.black_level = spec.imaging.black_level * wb_unit(wb_rng);
    }
  }
  std::vector<PersonLook> looks;
  const double hue0 = unit(rng);
  for (size_t i = 0; i < spec.people.size(); ++i) {
    const PersonSpec& ps = spec.people[i];
    PersonLook lk;
    const double h = 1.60 + 0.30 * unit(rng);
    lk.height_m = ps.height_m > 0 ? ps.height_m : h;
    // Golden-ratio hue spacing keeps shirts distinct for any number of people.
    const Eigen::Vector3d shirt = HsvToLinear(hue0 + 0.618034 * i, 0.55 + 0.35 * unit(rng), 0.6 + 0.35 * unit(rng));
    const Eigen::Vector3d trousers = HsvToLinear(unit(rng), 0.2 + 0.5 * unit(rng), 0.2 + 0.4 * unit(rng));
    lk.shirt = ps.shirt.minCoeff() >= 0 ? ps.shirt : shirt;
    lk.trousers = ps.trousers.minCoeff() >= 0 ? ps.trousers : trousers;
    const double tone = unit(rng);
    lk.skin = (1 - tone) * Eigen::Vector3d(0.78, 0.56, 0.44) + tone * Eigen::Vector3d(0.28, 0.17, 0.11);
    lk.hair = (0.03 + 0.25 * unit(rng)) * Eigen::Vector3d(1.0, 0.75, 0.55);
    looks.push_back(lk);
  }
  auto body_of = [&](size_t i, const PersonPose& pose) {
    Body b = MakeBody(static_cast<int>(i) + 1, pose);
    b.shirt = looks[i].shirt;
    b.trousers = looks[i].trousers;
    b.skin = looks[i].skin;
    b.hair = looks[i].hair;
    return b;
  };

  WriteCamerasOpenCv(out_dir / "calib" / "cameras.yaml", cameras);
  WorldScene world;
  world.far_radius_m = spec.far_radius_m;
  world.far_height_m = spec.far_height_m;
  world.ground_tile_m = spec.ground_tile_m;
  world.texture_seed = texture_seed;
  for (const auto& o : spec.occluders) world.occluders.push_back(MakeOccluder(o.name, o.parts, o.albedo));

  const auto t_render = std::chrono::steady_clock::now();
  // Per camera, once: the pixel rays and the static world's G-buffer along them.
  std::vector<CameraRays> rays(cameras.size());
  std::vector<StaticLayer> layers(cameras.size());
  std::uint64_t static_rays = 0;
  for (size_t c = 0; c < cameras.size(); ++c) {
    rays[c] = ComputeCameraRays(cameras[c]);
    layers[c] = ComputeStaticLayer(rays[c], world);
    static_rays += layers[c].t.size();
  }

  const int n_cams = static_cast<int>(cameras.size());
  int n_appearance_objects = 0;
  for (const auto& p : spec.people) n_appearance_objects += (!p.distractor && spec.appearance_frames > 0);
  std::unique_ptr<ProgressBar> progress_bar;
  if (opt.progress)
    progress_bar = std::make_unique<ProgressBar>(
        "synth " + spec.name, static_cast<long>(n_cams) * (spec.frames + 1 + n_appearance_objects * spec.appearance_frames));
  auto tick = [&](long n) {
    if (progress_bar) progress_bar->Tick(n);
  };
  std::atomic<std::uint64_t> total_rays{static_rays};
  std::atomic<std::int64_t> images{0};
  auto noise_seed = [&](std::uint32_t stream, int index, int cam) {
    return texture::Hash(spec.seed * 0x9e3779b9U ^ texture::Hash(stream ^ texture::Hash(index * 131u + cam)));
  };

  // Contact sheet cells: a few frames x up to 4 cameras.
  std::vector<int> sheet_cams;
  for (int k = 0; k < std::min(4, n_cams); ++k) sheet_cams.push_back(k * n_cams / std::min(4, n_cams));
  std::set<int> sheet_frames = {0, spec.frames / 2, spec.frames - 1};
  std::map<std::pair<int, int>, cv::Mat> thumbs;  // (row, col) -> thumbnail
  std::mutex thumbs_mutex;
  auto keep_thumb = [&](int row, int cam, const cv::Mat& img) {
    for (size_t k = 0; k < sheet_cams.size(); ++k)
      if (sheet_cams[k] == cam) {
        cv::Mat t = Thumb(img);
        std::lock_guard<std::mutex> lock(thumbs_mutex);
        thumbs[{row, static_cast<int>(k)}] = t;
      }
  };

  // ---- Background frames: the static scene under the lighting of frame 0; only noise changes. ----
  {
    world.light = LightAt(spec.light, 0.0);
    world.bodies.clear();
    tbb::parallel_for(0, n_cams, [&](int c) {
      const RenderedView view = RenderView(rays[c], layers[c], world);
      total_rays += view.rays;
      for (int b = 0; b < spec.background_frames; ++b) {
        const cv::Mat img = FormImage(view.radiance_rgb, responses[c], spec.imaging, noise_seed(0xB0u, b, c));
        WritePng(out_dir / "background" / cameras[c].name / (Frame6(b) + ".png"), img);
        ++images;
      }
      tick(1);
    });
  }

  // ---- Frames and per-frame ground truth. ----
  json frames_json = json::array();
  std::vector<std::vector<int>> present_frames(spec.people.size()), in_volume_frames(spec.people.size());
  int sheet_row = 0;
  for (int f = 0; f < spec.frames; ++f) {
    const double t = f / spec.fps;
    world.light = LightAt(spec.light, t);
    world.bodies.clear();
    std::vector<LabelledSolid> solids;
    std::vector<PersonPose> poses(spec.people.size());
    for (size_t i = 0; i < spec.people.size(); ++i) {
      poses[i] = PoseAt(spec.people[i], looks[i].height_m, t);
      if (!poses[i].present) continue;
      world.bodies.push_back(body_of(i, poses[i]));
      LabelledSolid s;
      s.label = static_cast<int>(i) + 1;
      for (const auto& c : poses[i].capsules) s.parts.push_back(c.shape);
      solids.push_back(s);
    }
    const bool sheet = sheet_frames.count(f) > 0;
    const int row = sheet ? sheet_row++ : -1;
    std::vector<cv::Mat> overlay(n_cams);
    tbb::parallel_for(0, n_cams, [&](int c) {
      const RenderedView view = RenderView(rays[c], layers[c], world);
      total_rays += view.rays;
      CameraResponse response_t = responses[c];
      response_t.gain_rgb = GainAt(responses[c], spec.imaging, t);
      const cv::Mat img = FormImage(view.radiance_rgb, response_t, spec.imaging, noise_seed(0xF0u, f, c));
      const std::string name = Frame6(f) + ".png";
      WritePng(out_dir / "frames" / cameras[c].name / name, img);
      WritePng(out_dir / "gt" / "masks" / cameras[c].name / name, view.visible_label);
      WritePng(out_dir / "gt" / "silhouettes" / cameras[c].name / name, view.silhouette_label);
      images += 3;
      if (sheet) keep_thumb(row, c, img);
      if (f == spec.frames / 2) overlay[c] = MaskOverlay(img, view.visible_label, view.silhouette_label);
      tick(1);
    });
    if (f == spec.frames / 2)
      for (int c = 0; c < n_cams; ++c) keep_thumb(static_cast<int>(sheet_frames.size()), c, overlay[c]);
    const auto counts = WriteOccupancyVdb(out_dir / "gt" / "occupancy" / (Frame6(f) + ".vdb"), spec.volume, solids, f, t);

    json fj{{"frame", f}, {"time_s", t}, {"sun_direction", Vec(world.light.to_sun)},
            {"sun_intensity", world.light.sun_intensity}, {"objects", json::array()}};
    for (size_t i = 0; i < spec.people.size(); ++i) {
      if (!poses[i].present) continue;
      const int label = static_cast<int>(i) + 1;
      const bool inside = InsideVolume(spec.volume, poses[i].bounds);
      const std::int64_t voxels = counts.count(label) ? counts.at(label) : 0;
      present_frames[i].push_back(f);
      if (inside) in_volume_frames[i].push_back(f);
      json caps = json::array();
      for (const auto& c : poses[i].capsules)
        caps.push_back({{"part", PartName(c.part)}, {"a", Vec(c.shape.a_m)}, {"b", Vec(c.shape.b_m)}, {"radius", c.shape.radius_m}});
      fj["objects"].push_back({{"label", label}, {"ground", Vec(poses[i].ground_m)}, {"heading", Vec(poses[i].heading)},
                               {"in_volume", inside}, {"partly_in_volume", voxels > 0}, {"occupied_voxels", voxels},
                               {"bounds_min", Vec(poses[i].bounds.min_m)}, {"bounds_max", Vec(poses[i].bounds.max_m)},
                               {"capsules", caps}});
    }
    frames_json.push_back(fj);
  }

  // ---- Appearance: each (non-distractor) person alone, at frames where it is inside the volume. ----
  std::vector<int> appearance_labels;
  if (spec.appearance_frames > 0) {
    for (size_t i = 0; i < spec.people.size(); ++i) {
      if (spec.people[i].distractor) continue;
      const std::vector<int>& pool = !in_volume_frames[i].empty() ? in_volume_frames[i] : present_frames[i];
      const int label = static_cast<int>(i) + 1;
      if (pool.empty()) {
        spdlog::warn("synth: person {} never appears; no appearance data for it", label);
        tick(static_cast<long>(n_cams) * spec.appearance_frames);
        continue;
      }
      appearance_labels.push_back(label);
      for (int a = 0; a < spec.appearance_frames; ++a) {
        const int f = pool[(pool.size() * (2 * a + 1)) / (2 * spec.appearance_frames)];
        const double t = f / spec.fps;
        world.light = LightAt(spec.light, t);
        world.bodies = {body_of(i, PoseAt(spec.people[i], looks[i].height_m, t))};
        tbb::parallel_for(0, n_cams, [&](int c) {
          const RenderedView view = RenderView(rays[c], layers[c], world);
          total_rays += view.rays;
          CameraResponse response_t = responses[c];
          response_t.gain_rgb = GainAt(responses[c], spec.imaging, t);
          const cv::Mat img = FormImage(view.radiance_rgb, response_t, spec.imaging, noise_seed(0xA0u + label, f, c));
          const fs::path dir = out_dir / "appearance" / std::to_string(label) / cameras[c].name;
          WritePng(dir / (Frame6(f) + ".png"), img);
          cv::Mat mask = (view.visible_label == label);  // 255 inside, 0 outside
          WritePng(dir / (Frame6(f) + ".mask.png"), mask);
          images += 2;
          tick(1);
        });
      }
    }
  }
  const double render_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_render).count();
  if (progress_bar) progress_bar->Finish();

  // ---- Static ground truth. ----
  std::vector<std::vector<Primitive>> occluder_parts;
  json occluders_json = json::array();
  for (const auto& o : spec.occluders) {
    occluder_parts.push_back(o.parts);
    const std::string mesh = "gt/meshes/" + o.name + ".ply";
    WritePrimitivesPly(out_dir / mesh, o.parts);
    json parts = json::array();
    for (const auto& p : o.parts) parts.push_back(PrimitiveJson(p));
    occluders_json.push_back({{"name", o.name}, {"mesh", mesh}, {"albedo", Vec(o.albedo)}, {"parts", parts}});
  }
  SynthSummary summary;
  summary.occluder_voxels = WriteOccluderVdb(out_dir / "gt" / "occluder.vdb", spec.volume, occluder_parts);

  json objects_json = json::array();
  for (size_t i = 0; i < spec.people.size(); ++i) {
    const auto& ps = spec.people[i];
    json path = json::array();
    for (const auto& w : ps.path_m) path.push_back(Vec(w));
    objects_json.push_back({{"label", static_cast<int>(i) + 1}, {"kind", "person"}, {"distractor", ps.distractor},
                            {"height_m", looks[i].height_m}, {"shirt_rgb", Vec(looks[i].shirt)},
                            {"trousers_rgb", Vec(looks[i].trousers)}, {"path", path}, {"loop", ps.loop},
                            {"speed_mps", ps.speed_mps}, {"start_s", ps.start_s},
                            {"frames_present", present_frames[i]}, {"frames_in_volume", in_volume_frames[i]}});
  }
  json cams_json = json::array();
  for (size_t c = 0; c < cameras.size(); ++c)
    cams_json.push_back({{"name", cameras[c].name}, {"gain_rgb", Vec(responses[c].gain_rgb)}, {"gamma", responses[c].gamma},
                         {"wb_phase_rad", Vec(responses[c].wb_phase_rad)}, {"wb_period_s", Vec(responses[c].wb_period_s)},
                         {"black_level", responses[c].black_level}, {"k1", cameras[c].dist[0]}, {"k2", cameras[c].dist[1]}, {"roll_deg", spec.cameras[c].roll_deg},
                         {"center", Vec(cameras[c].CenterInWorld())}});
  const json gt{{"version", 1}, {"generator", "obscura synth"}, {"source", spec.source}, {"name", spec.name},
                {"seed", spec.seed}, {"fps", spec.fps}, {"frame_range", {0, spec.frames - 1}}, {"ground_z", 0.0},
                {"volume", {{"min", Vec(spec.volume.min_m)}, {"max", Vec(spec.volume.max_m)}, {"voxel_size", spec.volume.voxel_size_m}}},
                {"cameras", cams_json}, {"occluders", occluders_json}, {"objects", objects_json}, {"frames", frames_json}};
  WriteTextFileAtomically(out_dir / "gt" / "objects.json", gt.dump(1) + "\n");

  // ---- scene.yaml (last of the dataset files: a reader that finds it finds everything). ----
  std::ostringstream y;
  y.precision(10);
  y << "# Generated by `obscura synth` from " << spec.source << " (seed " << spec.seed << ").\n"
    << "name: " << spec.name << "\ncalibration: calib/cameras.yaml\ncameras: [";
  for (size_t c = 0; c < cameras.size(); ++c) y << (c ? ", " : "") << cameras[c].name;
  y << "]\nframes: \"frames/{camera}/{frame:06d}.png\"\nbackground: \"background/{camera}/{frame:06d}.png\"\n"
    << "frame_range: [0, " << spec.frames - 1 << "]\nbackground_range: [0, " << spec.background_frames - 1 << "]\n"
    << "fps: " << spec.fps << "\nground_z: 0.0\nvolume:\n  min: [" << spec.volume.min_m.x() << ", " << spec.volume.min_m.y()
    << ", " << spec.volume.min_m.z() << "]\n  max: [" << spec.volume.max_m.x() << ", " << spec.volume.max_m.y() << ", "
    << spec.volume.max_m.z() << "]\nvoxel_size: " << spec.volume.voxel_size_m << "\n";
  if (!appearance_labels.empty()) {
    y << "objects:\n";
    for (int l : appearance_labels) y << "  - label: " << l << "\n    appearance: appearance/" << l << "\n";
  }
  WriteTextFileAtomically(out_dir / "scene.yaml", y.str());

  if (opt.contact_sheet && !thumbs.empty()) {
    int rows = 0, cols = static_cast<int>(sheet_cams.size()), cell_h = 0;
    for (const auto& [rc, img] : thumbs) { rows = std::max(rows, rc.first + 1); cell_h = std::max(cell_h, img.rows); }
    cv::Mat sheet(rows * cell_h, cols * kThumbWidth, CV_8UC3, cv::Scalar(0, 0, 0));
    std::vector<int> frame_of_row(sheet_frames.begin(), sheet_frames.end());
    for (const auto& [rc, img] : thumbs) {
      img.copyTo(sheet(cv::Rect(rc.second * kThumbWidth, rc.first * cell_h, img.cols, img.rows)));
      const std::string label = cameras[sheet_cams[rc.second]].name + " " +
                                (rc.first < static_cast<int>(frame_of_row.size()) ? "frame " + std::to_string(frame_of_row[rc.first])
                                                                                  : "gt masks, frame " + std::to_string(spec.frames / 2));
      cv::putText(sheet, label, cv::Point(rc.second * kThumbWidth + 4, rc.first * cell_h + 14), cv::FONT_HERSHEY_SIMPLEX,
                  0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    WritePng(out_dir / "contact_sheet.png", sheet);
  }

  summary.message = "ok";
  summary.frames = spec.frames;
  summary.cameras = n_cams;
  summary.images_written = images;
  summary.rays = total_rays;
  summary.render_wall_s = render_wall_s;
  summary.mrays_per_s = render_wall_s > 0 ? total_rays / render_wall_s / 1e6 : 0.0;
  summary.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  summary.cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  summary.mrays_per_cpu_s = summary.cpu_s > 0 ? total_rays / summary.cpu_s / 1e6 : 0.0;
  const json info{{"source", spec.source}, {"seed", spec.seed}, {"frames", spec.frames}, {"cameras", n_cams},
                  {"images_written", summary.images_written}, {"rays", summary.rays},
                  {"occluder_voxels", summary.occluder_voxels},
                  {"light", {{"sun_azimuth_deg", spec.light.sun_azimuth_deg}, {"sun_elevation_deg", spec.light.sun_elevation_deg},
                             {"sun_intensity", spec.light.sun_intensity}, {"ambient", spec.light.ambient},
                             {"azimuth_drift_deg_per_s", spec.light.azimuth_drift_deg_per_s},
                             {"clouds", spec.light.clouds}, {"cloud_size_m", spec.light.cloud_size_m},
                             {"cloud_speed_mps", spec.light.cloud_speed_mps}}},
                  {"imaging", {{"gain_jitter", spec.imaging.gain_jitter}, {"gamma_jitter", spec.imaging.gamma_jitter},
                               {"exposure", spec.imaging.exposure}, {"blur_sigma_px", spec.imaging.blur_sigma_px},
                               {"noise_sigma", spec.imaging.noise_sigma}, {"jpeg_quality", spec.imaging.jpeg_quality},
                               {"wb_drift", spec.imaging.wb_drift}, {"vignetting", spec.imaging.vignetting},
                               {"black_level", spec.imaging.black_level}}}};
  // Timings are not written to files (they would break byte-for-byte determinism); the CLI prints them.
  WriteTextFileAtomically(out_dir / "synth.json", info.dump(2) + "\n");
  return summary;
}

}  // namespace obscura::synth
