// SPDX-License-Identifier: Apache-2.0
/// @file randomize_test.cc
/// @brief `--randomize SEED`: deterministic per seed, different across seeds, covers the ranges the
/// benchmark needs (achromatic clothes, distortion on ~1/3 of the cameras), and the ground truth
/// still agrees with the images' geometry under distortion and camera roll.
#include "obscura/synth/randomize.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "common/temp_dir.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/scene.h"
#include "obscura/synth/generator.h"
#include "obscura/synth/ground_truth.h"

namespace obscura::synth {
namespace {
namespace fs = std::filesystem;

fs::path TestRoot() {
  static const obscura::testing::TempDir root("obscura_randomize_test_");
  return root.path();
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

SynthOptions Quiet() {
  SynthOptions o;
  o.progress = false;
  o.contact_sheet = false;
  return o;
}

SynthSpec TinyOfFrames(int frames) {
  SynthSpec s = LoadSynthSpec("tiny");
  s.frames = frames;
  return s;
}

// A flat list of the drawn numbers that matter (cameras, light, imaging, people).
std::vector<double> Fingerprint(const SynthSpec& s) {
  std::vector<double> f = {s.light.sun_azimuth_deg, s.light.sun_elevation_deg, s.light.clouds, s.imaging.exposure,
                           s.imaging.noise_sigma, static_cast<double>(s.imaging.jpeg_quality), s.imaging.wb_drift,
                           static_cast<double>(s.people.size())};
  for (const auto& c : s.cameras) {
    for (int a = 0; a < 3; ++a) f.push_back(c.position_m[a]);
    f.push_back(c.roll_deg);
    f.push_back(c.k1.value_or(-9));
  }
  for (const auto& p : s.people) {
    for (int a = 0; a < 3; ++a) f.push_back(p.shirt[a]);
    for (const auto& w : p.path_m) f.push_back(w.x());
  }
  for (const auto& o : s.occluders) f.push_back(o.parts[0].a_m.x());
  return f;
}

TEST(RandomizeSpec, SameSeedSameSceneOtherSeedOtherScene) {
  for (const char* preset : {"plaza", "cluster", "courtyard"}) {
    const SynthSpec base = LoadSynthSpec(preset);
    EXPECT_EQ(Fingerprint(RandomizeSpec(base, 7)), Fingerprint(RandomizeSpec(base, 7))) << preset;
    EXPECT_NE(Fingerprint(RandomizeSpec(base, 7)), Fingerprint(RandomizeSpec(base, 8))) << preset;
    EXPECT_EQ(RandomizeSpec(base, 7).seed, 7u);
  }
}

TEST(RandomizeSpec, DrawsAchromaticClothesAndDistortsAboutAThirdOfTheCameras) {
  const SynthSpec base = LoadSynthSpec("plaza");
  int cameras = 0, distorted = 0, rolled = 0, people = 0, grey = 0, counts_differ = 0;
  for (unsigned seed = 1; seed <= 100; ++seed) {
    const SynthSpec s = RandomizeSpec(base, seed);
    counts_differ += s.people.size() != base.people.size();
    for (const auto& c : s.cameras) {
      ++cameras;
      distorted += c.k1.value_or(0) != 0;
      rolled += std::abs(c.roll_deg) > 0.5;
      EXPECT_LE(std::abs(c.roll_deg), 5.0);
    }
    for (const auto& p : s.people) {
      if (p.distractor) continue;
      ++people;
      grey += p.shirt.maxCoeff() - p.shirt.minCoeff() < 1e-12;
    }
    EXPECT_NEAR(s.imaging.gain_jitter, 0.15, 1e-12);
    EXPECT_NEAR(s.imaging.gamma_jitter, 0.10, 1e-12);
  }
  EXPECT_NEAR(static_cast<double>(distorted) / cameras, 1.0 / 3.0, 0.1);
  EXPECT_GT(rolled, cameras / 2);
  EXPECT_NEAR(static_cast<double>(grey) / people, 0.3, 0.07);
  EXPECT_GT(counts_differ, 30);
}

TEST(RandomizeSpec, SameSeedGivesIdenticalBytesAndAnotherSeedOtherImages) {
  const fs::path a = TestRoot() / "a", b = TestRoot() / "b", c = TestRoot() / "c";
  GenerateDataset(RandomizeSpec(TinyOfFrames(2), 11), a, Quiet());
  GenerateDataset(RandomizeSpec(TinyOfFrames(2), 11), b, Quiet());
  GenerateDataset(RandomizeSpec(TinyOfFrames(2), 12), c, Quiet());
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file() || e.path().extension() == ".vdb") continue;  // VDB headers hold a UUID
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(ReadBytes(e.path()), ReadBytes(b / rel)) << rel;
    ++compared;
  }
  EXPECT_GT(compared, 20);
  EXPECT_NE(ReadBytes(a / "frames" / "cam00" / "000001.png"), ReadBytes(c / "frames" / "cam00" / "000001.png"));
  EXPECT_NE(ReadBytes(a / "calib" / "cameras.yaml"), ReadBytes(c / "calib" / "cameras.yaml"));
}

TEST(RandomizeSpec, OccupiedVoxelsProjectInsideTheSilhouettesOfDistortedRolledCameras) {
  SynthSpec s = RandomizeSpec(TinyOfFrames(3), 21);
  for (auto& c : s.cameras) {  // every camera distorted and rolled: the hardest case
    c.k1 = -0.2;
    c.k2 = 0.04;
    c.roll_deg = 5.0;
  }
  const fs::path dir = TestRoot() / "distorted";
  GenerateDataset(s, dir, Quiet());
  const std::vector<Camera> cams = ReadCamerasOpenCv(dir / "calib" / "cameras.yaml");
  const Scene scene = LoadScene(dir / "scene.yaml");
  long checked = 0, exact = 0, near_count = 0;
  for (int f = 0; f < 3; ++f) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d", f);
    const auto voxels = ReadVdbVoxels(dir / "gt" / "occupancy" / (std::string(name) + ".vdb"), "label");
    for (const Camera& cam : cams) {
      EXPECT_TRUE(cam.HasDistortion());
      const cv::Mat sil = cv::imread((dir / "gt" / "silhouettes" / cam.name / (std::string(name) + ".png")).string(),
                                     cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(sil.empty());
      for (const auto& [ijk, label] : voxels) {
        const auto px = cam.Project(scene.volume.VoxelCenter(Eigen::Vector3i(ijk[0], ijk[1], ijk[2])));
        if (!px || !cam.InImage(*px)) continue;
        const int u = static_cast<int>(std::lround(px->x())), v = static_cast<int>(std::lround(px->y()));
        ++checked;
        exact += sil.at<uchar>(v, u) > 0;  // some person (people may stand in front of each other)
        bool near = false;
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du)
            near |= sil.at<uchar>(std::clamp(v + dv, 0, sil.rows - 1), std::clamp(u + du, 0, sil.cols - 1)) > 0;
        near_count += near;
      }
    }
  }
  ASSERT_GT(checked, 1000);
  EXPECT_EQ(near_count, checked);
  EXPECT_GT(exact, 0.95 * checked);
}

}  // namespace
}  // namespace obscura::synth
