#include <gtest/gtest.h>
#include <fstream>
#include "multiobject/two_person_fixture.h"
namespace obscura::multiobject {
TEST(Debug, Scene) {
  AnalyticPerson a, b;
  a.label = 1; a.center_xy_m = {-0.28, 0.0}; a.bgr = cv::Vec3b(40, 40, 200);
  b.label = 2; b.center_xy_m = {0.28, 0.05}; b.bgr = cv::Vec3b(200, 60, 30);
  auto s = testing::BuildScene({a, b}, 4, 0.04);
  for (size_t i = 0; i < s.cameras.size(); ++i) {
    int fg = cv::countNonZero(s.views.visible_label[i]);
    std::printf("view %zu fg pixels %d roi %d %d %d %d\n", i, fg, s.projections.roi[i].x, s.projections.roi[i].y, s.projections.roi[i].width, s.projections.roi[i].height);
    std::ofstream f("/tmp/mo_view" + std::to_string(i) + ".pgm");
    f << "P5 " << s.cameras[i].image_width << " " << s.cameras[i].image_height << " 255\n";
    for (int y = 0; y < s.cameras[i].image_height; ++y) for (int x = 0; x < s.cameras[i].image_width; ++x) f.put((char)(s.views.visible_label[i].at<int>(y,x) * 100));
  }
  long hist[5][2] = {};
  for (size_t v = 0; v < s.active.size(); ++v) {
    int seen = 0; for (int i = 0; i < 4; ++i) seen += s.projections.Seen(v, i);
    hist[seen][s.hull.Row(v)[1] >= 0.5f]++;
  }
  for (int k = 0; k < 5; ++k) std::printf("seen %d: low %ld high %ld\n", k, hist[k][0], hist[k][1]);
  std::printf("active %zu\n", s.active.size());
  for (size_t v = 0; v < s.active.size(); v += 5000) {
    auto c = s.active.Center(v);
    std::printf("voxel %.2f %.2f %.2f hull %.3f\n", c.x(), c.y(), c.z(), s.hull.Row(v)[1]);
    for (int i = 0; i < 4; ++i) {
      int px = s.projections.pixel[v * 4 + i];
      int W = s.cameras[i].image_width;
      std::printf("  view %d px %d,%d label %d logbg %.2f terms %.3f %.3f\n", i, px % W, px / W, s.views.visible_label[i].at<int>(px / W, px % W), s.views.log_background[i].at<float>(px / W, px % W), s.terms[i].AtPixel(px)[0], s.terms[i].AtPixel(px)[3]);
    }
  }
}
}
