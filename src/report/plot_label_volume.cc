// SPDX-License-Identifier: Apache-2.0
/// @file plot_label_volume.cc
/// @brief Per-label volume over time (see plot_label_volume.h).
#include "obscura/report/plot_label_volume.h"

#include <algorithm>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>

#include "obscura/report/plot_line_chart.h"

namespace obscura {

PlotImage RenderLabelVolumePlot(const std::vector<multiobject::TrackRecord>& tracks,
                                const std::vector<VolumeSample>& unknown_volume) {
  if (tracks.empty() && unknown_volume.empty()) return {};
  std::map<int, std::vector<const multiobject::TrackRecord*>> by_label;
  for (const auto& t : tracks) by_label[t.label].push_back(&t);
  std::vector<LineSeries> series;
  std::vector<std::pair<int, cv::Point2d>> new_points;  // label, (frame, volume) of `new` rows
  for (auto& [label, rows] : by_label) {
    std::stable_sort(rows.begin(), rows.end(), [](auto* a, auto* b) { return a->frame < b->frame; });
    LineSeries s{LabelName(label), LabelColor(label), {}, 2};
    for (const auto* r : rows) {
      // A frame gap (the label did not exist or was not written) breaks the line.
      if (!s.points.empty() && r->frame > s.points.back().x + 1)
        s.points.emplace_back(s.points.back().x + 1, std::numeric_limits<double>::quiet_NaN());
      s.points.emplace_back(r->frame, r->volume_m3);
      if (r->state == "new") new_points.emplace_back(label, cv::Point2d(r->frame, r->volume_m3));
    }
    series.push_back(std::move(s));
  }
  if (!unknown_volume.empty()) {
    LineSeries u{LabelName(-1), LabelColor(-1), {}, 2};
    std::vector<VolumeSample> sorted = unknown_volume;
    std::stable_sort(sorted.begin(), sorted.end(), [](auto& a, auto& b) { return a.frame < b.frame; });
    for (const auto& v : sorted) u.points.emplace_back(v.frame, v.volume_m3);
    series.push_back(std::move(u));
  }
  PlotImage plot = RenderLineChart(series, {"Volume per label over time (Fig. 14)", "frame", "volume (m^3)"});
  if (plot.empty()) return plot;
  for (const auto& [label, p] : new_points) {  // ring at the frame a label was created
    const cv::Point2d q = plot.axes.ToPixel(p.x, p.y);
    cv::circle(plot.image, cv::Point(static_cast<int>(q.x), static_cast<int>(q.y)), 6, LabelColor(label), 2,
               cv::LINE_AA);
  }
  return plot;
}

}  // namespace obscura
