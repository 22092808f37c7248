// SPDX-License-Identifier: Apache-2.0
/// @file occluder_benchmark.cc
/// @brief Occluder update per frame on a plaza-sized scene: 6 x 6 x 2.2 m at 4 cm (1.28 M occluder
///        voxels), 9 cameras 720x480 on a ring, 3 people as a 2 cm dynamic FloatGrid (a hull-like
///        core p = 0.97 plus a soft shell). Reports seconds per frame (total and per stage) and
///        resident memory after 100 and after all frames (flat memory = no per-frame growth
///        beyond the map's own new voxels).
///
/// Run: bench_occluder --benchmark_filter=Plaza/ (timing, 20 frames) or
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

struct Plaza {
  std::vector<Camera> cameras;
  obscura::VolumeSpec volume;
  std::vector<PlazaFrame> frames;  // distinct people configurations, cycled
  Plaza() {
    openvdb::initialize();
    volume.min_m = Eigen::Vector3d(-3, -3, 0);
    volume.max_m = Eigen::Vector3d(3, 3, 2.2);
    volume.voxel_size_m = 0.04;
    for (int i = 0; i < 9; ++i) {
      const double a = 2 * M_PI * i / 9;
      cameras.push_back(LookAt(Eigen::Vector3d(5.5 * std::cos(a), 5.5 * std::sin(a), 2.8),
                               Eigen::Vector3d(0, 0, 1), 720, 480, 420));
    }
    const double r = 0.2, h = 1.75, dyn = 0.02;
    for (int k = 0; k < 6; ++k) {
      std::vector<Eigen::Vector3d> people;
      for (int p = 0; p < 3; ++p) {
        const double a = 2 * M_PI * p / 3 + 0.35 * k;
        people.emplace_back((1.0 + 0.6 * p) * std::cos(a), (1.0 + 0.6 * p) * std::sin(a), 0.0);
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

void RunPlaza(benchmark::State& state) {
  const Plaza& plaza = SharedPlaza();
  obscura::OccluderIntegrator integrator(plaza.cameras, plaza.volume, 0.04);
  obscura::OccluderMapOptions options;
  obscura::OccluderMap map(options, static_cast<int>(plaza.cameras.size()));
  long frame = 0;
  double rss_100 = 0, updated = 0, pool = 0, buffers = 0, evidence = 0, tree = 0;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    const PlazaFrame& f = plaza.frames[frame % plaza.frames.size()];
    const auto s = integrator.Integrate(*f.p_object, f.share, static_cast<int>(frame), &map);
    updated += s.voxels_updated;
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
  state.counters["map_voxels"] = static_cast<double>(map.NumVoxels());
  state.counters["s_pool"] = pool / n;
  state.counters["s_buffers"] = buffers / n;
  state.counters["s_evidence"] = evidence / n;
  state.counters["s_tree"] = tree / n;
  state.counters["rss_mb_at_100"] = rss_100;
  state.counters["rss_mb_at_end"] = ResidentMb();
  // Integrator scratch (sparse P_G, chunked evidence, depth buffers, 1 byte per lattice voxel).
  state.counters["scratch_mb"] = static_cast<double>(integrator.ScratchBytes()) / (1024.0 * 1024.0);
  state.counters["map_mb"] = static_cast<double>(map.Info().memory_bytes) / (1024.0 * 1024.0);
}

BENCHMARK(RunPlaza)->Name("OccluderUpdate/Plaza")->Iterations(10)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(RunPlaza)->Name("OccluderUpdate/PlazaMemoryShort")->Iterations(200)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(RunPlaza)->Name("OccluderUpdate/PlazaMemory")->Iterations(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
