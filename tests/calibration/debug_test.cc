#include <gtest/gtest.h>
#include <cstdio>
#include "analytic_spheres.h"
#include "obscura/calibration/refine_calibration.h"
namespace obscura::calibration {
TEST(Debug, Values) {
  const auto scene = testing::MakeSphereScene(6, 4);
  std::vector<FrameSilhouettes> frames;
  std::vector<ContourSample> samples;
  RefineOptions options;
  testing::BuildSilhouettes(testing::RenderAll(scene), options.samples, &frames, &samples);
  auto terms = FindFrontierTerms(scene.cameras, frames, samples, scene.volume, options.search, options.frontier);
  std::vector<double> v;
  for (auto& t : terms) v.push_back(t.value_px);
  std::sort(v.begin(), v.end());
  printf("n=%zu\n", v.size());
  for (double q : {0.0, 0.02, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 0.98, 1.0}) printf("q%.2f: %.3f\n", q, v[std::min(v.size()-1, size_t(q * v.size()))]);
  int k = 0;
  for (auto& t : terms) if (std::abs(t.value_px) > 2 && k++ < 10) { auto& s = samples[t.sample]; printf("f%d i%d j%d px(%.1f,%.1f) n(%.2f,%.2f) z=%.2f v=%.2f\n", s.frame_slot, s.view, t.other_view, s.pixel.x(), s.pixel.y(), s.normal.x(), s.normal.y(), t.depth, t.value_px); }
}
}
