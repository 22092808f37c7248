// SPDX-License-Identifier: Apache-2.0
/// @file occluder_benchmark.cc
/// @brief Occluder update per frame on a plaza-sized scene: 6 x 6 x 2.2 m at 4 cm (1.28 M occluder
///        voxels), 9 cameras 720x480 on a ring, 3 people as a 2 cm dynamic FloatGrid (a hull-like
///        core p = 0.97 plus a soft shell). Reports seconds per frame (total and per stage) and
///        resident memory after 100 and after all frames (flat memory = no per-frame growth
///        beyond the map's own new voxels).
///
/// Run: bench_occluder --benchmark_filter=Plaza/ (timing, 10 frames; PlazaNoCull: the same
///      without frustum culling; Courtyard / CourtyardNoCull: 40 x 40 x 4 m, 10^8 voxels;
///      Courtyard8cm: the same rig at 8 cm, as the map budget gives courtyard-s1) or
///      bench_occluder --benchmark_filter=PlazaMemory$ (1000 frames, several minutes;
///      PlazaMemoryShort: 200 frames). The memory modes print RSS every 100 frames on stderr.
#include <benchmark/benchmark.h>
#include <openvdb/openvdb.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <limits>
#include <vector>

#include "obscura/occluder/occluder_integrator.h"
#include "obscura/occluder/occluder_map.h"

namespace {

using obscura::Camera;

double ProcessCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double ResidentMb() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return pages_resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

Camera LookAt(const Eigen::Vector3d& c, const Eigen::Vector3d& target, int w, int h, double f) {
  const Eigen::Vector3d fwd = (target - c).normalized();
  const Eigen::Vector3d right = fwd.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = fwd.cross(right);
  Camera cam;
  cam.image_width = w;
  cam.image_height = h;
  cam.K << f, 0, 0.5 * w - 0.5, 0, f, 0.5 * h - 0.5, 0, 0, 1;
  cam.cam_from_world_R.row(0) = right.transpose();
  cam.cam_from_world_R.row(1) = down.transpose();
  cam.cam_from_world_R.row(2) = fwd.transpose();
  cam.cam_from_world_t = -cam.cam_from_world_R * c;
  return cam;
}

// Ray / vertical capsule (base centre b, radius r, height h): true if hit.
bool HitsCapsule(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& b,
                 double r, double h) {
  // Closest approach between the ray and the capsule's axis segment.
  const Eigen::Vector3d a0(b.x(), b.y(), r), a1(b.x(), b.y(), h - r);
  const Eigen::Vector3d u = a1 - a0, w0 = o - a0;
  const double A = d.dot(d), B = d.dot(u), C = u.dot(u), D = d.dot(w0), E = u.dot(w0);
  const double den = A * C - B * B;
  double s = den > 1e-12 ? (B * E - C * D) / den : 0.0, t = den > 1e-12 ? (A * E - B * D) / den : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  s = std::max(0.0, (t * B - D) / A);
  return ((o + s * d) - (a0 + t * u)).norm() <= r;
}

struct PlazaFrame {
  openvdb::FloatGrid::Ptr p_object;
  std::vector<cv::Mat> share;
};

/// The rig and volume of a benchmark scene: plaza (6 x 6 x 2.2 m, 9 cameras 720x480, 3 people)
/// or courtyard (40 x 40 x 4 m, 12 cameras 1280x720 on a 30 m ring at 8 m, 8 people, as the
/// synth preset).
struct SceneSpec {
  double half_extent_m, height_m, ring_radius_m, camera_z_m, focal_px;
  int cameras, width, height, people;
  double people_ring0_m, people_ring_step_m;
};
const SceneSpec kPlazaSpec{3.0, 2.2, 5.5, 2.8, 420, 9, 720, 480, 3, 1.0, 0.6};
const SceneSpec kCourtyardSpec{20.0, 4.0, 30.0, 8.0, 834, 12, 1280, 720, 8, 2.0, 2.0};

struct Plaza {
  std::vector<Camera> cameras;
  obscura::VolumeSpec volume;
  std::vector<PlazaFrame> frames;  // distinct people configurations, cycled
  explicit Plaza(const SceneSpec& spec = kPlazaSpec) {
    openvdb::initialize();
    volume.min_m = Eigen::Vector3d(-spec.half_extent_m, -spec.half_extent_m, 0);
    volume.max_m = Eigen::Vector3d(spec.half_extent_m, spec.half_extent_m, spec.height_m);
    volume.voxel_size_m = 0.04;
    for (int i = 0; i < spec.cameras; ++i) {
      const double a = 2 * M_PI * i / spec.cameras;
      cameras.push_back(LookAt(Eigen::Vector3d(spec.ring_radius_m * std::cos(a),
                                               spec.ring_radius_m * std::sin(a), spec.camera_z_m),
                               Eigen::Vector3d(0, 0, 1), spec.width, spec.height, spec.focal_px));
    }
    const double r = 0.2, h = 1.75, dyn = 0.02;
    for (int k = 0; k < 6; ++k) {
      std::vector<Eigen::Vector3d> people;
      for (int p = 0; p < spec.people; ++p) {
        const double a = 2 * M_PI * p / spec.people + 0.35 * k;
        const double rho = spec.people_ring0_m + spec.people_ring_step_m * p;
        people.emplace_back(rho * std::cos(a), rho * std::sin(a), 0.0);
      }
      PlazaFrame f;
      f.p_object = openvdb::FloatGrid::create(0.0f);
      f.p_object->setTransform(openvdb::math::Transform::createLinearTransform(dyn));
      auto acc = f.p_object->getAccessor();
      for (const auto& b : people)
        for (int i = -15; i <= 15; ++i)
          for (int j = -15; j <= 15; ++j)
            for (int z = 0; z * dyn <= h + 0.06; ++z) {
              const Eigen::Vector3d x(b.x() + i * dyn, b.y() + j * dyn, z * dyn);
              const double rho = (x - b).head<2>().norm();
              // Hull-like: a core of p = 0.97 inside the person, a soft shell out to +8 cm.
              const double p = rho <= r ? 0.97 : std::max(0.0, 0.97 - (rho - r) / 0.08);
              if (p < 0.01) continue;
              const openvdb::Coord c(static_cast<int>(std::lround(x.x() / dyn)),
                                     static_cast<int>(std::lround(x.y() / dyn)), z);
              acc.setValue(c, std::max(acc.getValue(c), static_cast<float>(p)));
            }
      for (const Camera& cam : cameras) {
        cv::Mat m(cam.image_height, cam.image_width, CV_32FC1, cv::Scalar(0));
        for (int v = 0; v < cam.image_height; ++v)
          for (int u = 0; u < cam.image_width; ++u) {
            const obscura::Ray ray = cam.PixelRay(Eigen::Vector2d(u, v));
            for (const auto& b : people)
              if (HitsCapsule(ray.origin_in_world, ray.direction_in_world, b, r, h)) {
                m.at<float>(v, u) = 1.0f;
                break;
              }
          }
        f.share.push_back(m);
      }
      frames.push_back(std::move(f));
    }
  }
};

const Plaza& SharedPlaza() {
  static const Plaza plaza;
  return plaza;
}
const Plaza& SharedCourtyard() {
  static const Plaza courtyard(kCourtyardSpec);
  return courtyard;
}

void RunPlazaWith(benchmark::State& state, bool cull_frusta, const Plaza& plaza = SharedPlaza(),
                  double resolution_m = 0.04) {
  obscura::OccluderIntegratorOptions integrator_options;
  integrator_options.cull_frusta = cull_frusta;
  obscura::OccluderIntegrator integrator(plaza.cameras, plaza.volume, resolution_m, integrator_options);
  obscura::OccluderMapOptions options;
  options.resolution_m = resolution_m;
  obscura::OccluderMap map(options, static_cast<int>(plaza.cameras.size()));
  long frame = 0;
  double rss_100 = 0, updated = 0, visited = 0, pool = 0, buffers = 0, evidence = 0, tree = 0;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    const PlazaFrame& f = plaza.frames[frame % plaza.frames.size()];
    const auto s = integrator.Integrate(*f.p_object, f.share, static_cast<int>(frame), &map);
    updated += s.voxels_updated;
    visited += s.voxels_visited;
    pool += s.seconds_pool;
    buffers += s.seconds_buffers;
    evidence += s.seconds_evidence;
    tree += s.seconds_tree;
    if (++frame == 100) rss_100 = ResidentMb();
    // Every 100 frames (memory modes): a progress line on stderr, so a run cut short still shows
    // whether memory stays flat.
    if (frame % 100 == 0)
      std::fprintf(stderr, "[occluder bench] frame %ld: rss %.1f MB, map %ld voxels, %.3f cpu s/frame so far\n",
                   frame, ResidentMb(), map.NumVoxels(), (ProcessCpuSeconds() - cpu0) / frame);
  }
  const double n = static_cast<double>(frame);
  // Process CPU time over all threads: on a loaded machine wall time overstates the cost.
  state.counters["cpu_s_per_frame"] = (ProcessCpuSeconds() - cpu0) / n;
  state.counters["voxels_updated"] = updated / n;
  state.counters["voxels_visited"] = visited / n;
  state.counters["map_voxels"] = static_cast<double>(map.NumVoxels());
  state.counters["s_pool"] = pool / n;
  state.counters["s_buffers"] = buffers / n;
  state.counters["s_evidence"] = evidence / n;
  state.counters["s_tree"] = tree / n;
  state.counters["rss_mb_at_100"] = rss_100;
  state.counters["rss_mb_at_end"] = ResidentMb();
  // Integrator scratch (sparse P_G, chunked evidence, depth buffers, per-block pixel boxes).
  state.counters["scratch_mb"] = static_cast<double>(integrator.ScratchBytes()) / (1024.0 * 1024.0);
  state.counters["map_mb"] = static_cast<double>(map.Info().memory_bytes) / (1024.0 * 1024.0);
}

void RunPlaza(benchmark::State& state) { RunPlazaWith(state, true); }
/// The reference path (every lattice voxel projected into every view), for the culling speed-up.
void RunPlazaNoCull(benchmark::State& state) { RunPlazaWith(state, false); }
/// Courtyard-sized (10^8 lattice voxels): the culling's case. 3 frames each.
void RunCourtyard(benchmark::State& state) { RunPlazaWith(state, true, SharedCourtyard()); }
void RunCourtyardNoCull(benchmark::State& state) { RunPlazaWith(state, false, SharedCourtyard()); }
/// The courtyard rig at 8 cm (1.28e7 lattice voxels), the resolution the pipeline's map budget
/// gives courtyard-s1 (docs/occluder.md, "Memory budget"). 6 frames, one per people configuration.
void RunCourtyard8cm(benchmark::State& state) { RunPlazaWith(state, true, SharedCourtyard(), 0.08); }

BENCHMARK(RunPlaza)->Name("OccluderUpdate/Plaza")->Iterations(10)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(RunPlazaNoCull)->Name("OccluderUpdate/PlazaNoCull")->Iterations(10)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(RunCourtyard)->Name("OccluderUpdate/Courtyard")->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(RunCourtyard8cm)->Name("OccluderUpdate/Courtyard8cm")->Iterations(6)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(RunCourtyardNoCull)->Name("OccluderUpdate/CourtyardNoCull")->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(RunPlaza)->Name("OccluderUpdate/PlazaMemoryShort")->Iterations(200)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(RunPlaza)->Name("OccluderUpdate/PlazaMemory")->Iterations(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
