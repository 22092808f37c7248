// SPDX-License-Identifier: Apache-2.0
/// @file plot_occluder_volume.cc
/// @brief Occluder volume over time (see plot_occluder_volume.h).
#include "obscura/report/plot_occluder_volume.h"

#include "obscura/report/plot_line_chart.h"

namespace obscura {

PlotImage RenderOccluderVolumePlot(const std::vector<OccluderVolumeSample>& samples) {
  if (samples.empty()) return {};
  LineSeries raw{"p(O) >= 0.5", cv::Scalar(40, 39, 214), {}, 2};
  LineSeries reliable{"and R > 0.8", cv::Scalar(180, 119, 31), {}, 2};
  for (const auto& s : samples) {
    raw.points.emplace_back(s.frame, s.volume_m3);
    reliable.points.emplace_back(s.frame, s.reliable_volume_m3);
  }
  return RenderLineChart({raw, reliable}, {"Occluder volume over time (raw and reliable)", "frame", "volume (m^3)"});
}

}  // namespace obscura
