// SPDX-License-Identifier: Apache-2.0
/// @file report.cc
/// @brief Contact sheet + index.html of a run (see report.h).
#include "obscura/report/report.h"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "obscura/core/atomic_file.h"
#include "obscura/core/options_error.h"
#include "obscura/report/plot_label_overlay.h"
#include "obscura/report/plot_run_summary.h"
#include "obscura/report/plot_view_occlusion.h"
#include "obscura/report/reprojection.h"

namespace obscura {
namespace fs = std::filesystem;
namespace {

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

/// One plot of index.html: file name, heading, caption (how to read it; HTML).
struct PlotEntry {
  std::string file, heading, caption;
};

}  // namespace

bool ReportOptions::Check(std::string* error) const {
  if (!sheet.Check(error) || !occluder_slices.Check(error) || !tracks.Check(error)) return false;
  if (!(threshold > 0 && threshold <= 1)) {
    *error = "threshold must be in (0, 1], got " + std::to_string(threshold);
    return false;
  }
  if (!(label_overlay_alpha >= 0 && label_overlay_alpha <= 1)) {
    *error = "label_overlay_alpha must be in [0, 1], got " + std::to_string(label_overlay_alpha);
    return false;
  }
  return true;
}

ReportResult WriteReport(const fs::path& report_dir, const std::vector<Camera>& cameras, const ReportInput& input,
                         const ReportOptions& options) {
  CheckOptions(options, "report options");
  ReportResult result;
  std::vector<ContactSheetCell> cells;
  // The known occluder: what hides the reconstruction in a view is not scored (plot_view_occlusion.h).
  OcclusionPriorOptions reliable;
  reliable.reliability_min = options.occluder_slices.reliability_min;
  const std::vector<FrontOccluderBuffer> front =
      input.occluder ? FrontOccluderBuffer::Build(*input.occluder, cameras, reliable) : std::vector<FrontOccluderBuffer>{};
  for (const ReportFrame& f : input.frames) {
    if (!f.p_object) continue;
    const std::vector<cv::Mat> reprojected = ReprojectOccupancy(*f.p_object, options.threshold, cameras);
    const std::vector<cv::Mat> occluded = front.empty() ? std::vector<cv::Mat>(cameras.size())
                                                        : OccludedReprojection(*f.p_object, options.threshold, cameras, front);
    ReprojectionRecord rec;
    rec.frame = f.frame;
    for (size_t v = 0; v < cameras.size(); ++v) {
      const double iou = MaskIoU(reprojected[v], f.reference[v]);
      const double iou_visible = MaskIoUOutside(reprojected[v], f.reference[v], occluded[v]);
      const double reprojected_px = cv::countNonZero(reprojected[v] >= 128);
      const double occluded_fraction =
          occluded[v].empty() || reprojected_px == 0 ? 0.0 : cv::countNonZero(occluded[v] >= 128) / reprojected_px;
      rec.iou_per_view.push_back(iou);
      rec.iou_visible_per_view.push_back(iou_visible);
      rec.occluded_fraction_per_view.push_back(occluded_fraction);
      rec.coverage_per_view.push_back(MaskCoverage(reprojected[v], f.reference[v]));
      ContactSheetCell cell;
      cell.image_bgr = occluded_fraction > 0 ? DrawOccludedPart(f.images[v], occluded[v]) : f.images[v];
      cell.silhouette = reprojected[v];
      cell.reference = f.reference[v];
      cell.caption = "frame " + std::to_string(f.frame) + "  " + cameras[v].name + "  IoU " +
                     Fixed(occluded_fraction > 0 ? iou_visible : iou, 3) +
                     (occluded_fraction > 0 ? " (" + Fixed(100 * occluded_fraction, 0) + "% hidden)" : "");
      cells.push_back(std::move(cell));
    }
    result.reprojection.push_back(std::move(rec));
  }
  const cv::Mat sheet = RenderContactSheet(cells, options.sheet);
  result.contact_sheet = report_dir / "contact_sheet.png";
  WriteFileAtomically(result.contact_sheet, [&](const fs::path& tmp) {
    if (!cv::imwrite(tmp.string(), sheet)) throw std::runtime_error("cannot write " + tmp.string());
  });

  // Plots: each only when its input is present (docs/report.md says how to read them).
  std::vector<PlotEntry> entries;
  auto write_plot = [&](const cv::Mat& image, PlotEntry entry) {
    const fs::path path = report_dir / entry.file;
    if (image.empty()) {  // no input: no plot, and none left over from an earlier run in this folder
      std::error_code ec;
      fs::remove(path, ec);
      return;
    }
    WritePlotPng(path, image);
    result.plots.push_back(path);
    entries.push_back(std::move(entry));
  };
  const std::string r_min = Fixed(options.occluder_slices.reliability_min, 2);
  if (input.occluder) {
    const std::string masking = "Colour: the highest p(O) (eq. 10) among the reliable voxels (R &gt; " + r_min +
                                ", eq. 12) of each column, blue 0 to red 1; mid grey: evidence, but no reliable voxel "
                                "(masked); light grey: no evidence (prior). World metres.";
    write_plot(RenderOccluderSlice(*input.occluder, input.volume, OccluderSliceView::kTop, options.occluder_slices).image,
               {"occluder_top.png", "Occluder map, top view",
                std::string(options.occluder_slices.top_slice_height_m ? "Horizontal slice of the map. "
                                                                       : "Maximum over z of the map. ") +
                    masking});
    write_plot(RenderOccluderSlice(*input.occluder, input.volume, OccluderSliceView::kSide, options.occluder_slices).image,
               {"occluder_side.png", "Occluder map, side view",
                "Maximum over y of the map (the x-z plane). " + masking});
  } else {
    write_plot(cv::Mat(), {"occluder_top.png", "", ""});  // removes a stale one
    write_plot(cv::Mat(), {"occluder_side.png", "", ""});
  }
  write_plot(RenderOccluderVolumePlot(input.occluder_volume).image,
             {"occluder_volume.png", "Occluder volume over time",
              "Volume of the voxels with p(O) &ge; 0.5 (red) and, of those, with R &gt; " + r_min +
                  " (blue) after each occluder update (as the paper's Fig. 9(c)). The raw volume overshoots early "
                  "and settles; the reliable one grows in steps when a person passes behind an occluder."});
  write_plot(RenderLabelVolumePlot(input.tracks, input.unknown_volume).image,
             {"label_volume.png", "Volume per label over time",
              "Per label, the volume of its voxels (tracks.csv; as the paper's Fig. 14), U in grey where known. "
              "A ring marks the frame a label was created; a curve near zero is a label that left the volume."});
  write_plot(RenderTrackPlot(input.tracks, input.volume, options.tracks).image,
             {"tracks_top.png", "Ground-plane tracks",
              "Top view of each label's ground-plane position (tracks.csv rows new and tracked), one colour per "
              "label; ring = first position, dot = last; dashed: the volume's footprint."});
  write_plot(RenderLabelOverlaySheet(input.frames, cameras, options.sheet, options.label_overlay_alpha),
             {"label_overlay.png", "Labels on the camera images",
              "Each frame's label grid reprojected in every view: one colour per label (as in the plots above), "
              "U in grey; the label nearer the camera is drawn on top."});

  OccluderThresholds thresholds;
  thresholds.reliability_min = options.occluder_slices.reliability_min;
  const std::string scene3d =
      Scene3dReportSection(report_dir, input.scene3d, input.volume, cameras, input.occluder, thresholds);
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Obscura report: "
       << HtmlEscape(input.title) << "</title>\n<style>body{font-family:sans-serif;background:#202020;color:#ddd}"
       << "table{border-collapse:collapse}td,th{border:1px solid #555;padding:2px 6px;text-align:right}"
       << "img{max-width:100%}" << RunSummaryCss() << "</style></head><body>\n<h1>" << HtmlEscape(input.title)
       << "</h1>\n" << RunSummaryHtml() << scene3d << "<h2>Camera views</h2>\n"
       << "<p>Reconstruction (p &ge; " << Fixed(options.threshold, 2)
       << ") reprojected on the camera images: magenta fill, yellow contour. The green contour is the "
       << "reference the IoU is measured against: "
       << (input.reference == "masks" ? "the given masks" : "the per-pixel foreground decision (evidence &gt; 0)")
       << ".</p>\n<img src=\"contact_sheet.png\" alt=\"contact sheet\">\n<h2>Reprojection IoU per view</h2>\n"
       << "<table><tr><th>frame</th>";
  for (const auto& name : input.camera_names) html << "<th>" << HtmlEscape(name) << "</th>";
  html << "</tr>\n";
  for (const auto& rec : result.reprojection) {
    html << "<tr><td>" << rec.frame << "</td>";
    for (size_t v = 0; v < rec.iou_per_view.size(); ++v)
      html << ReprojectionCellHtml(rec.iou_per_view[v], rec.iou_visible_per_view[v], rec.occluded_fraction_per_view[v]);
    html << "</tr>\n";
  }
  html << "</table>\n" << ReprojectionTableNoteHtml();
  for (const PlotEntry& e : entries)
    html << "<h2>" << HtmlEscape(e.heading) << "</h2>\n<p>" << e.caption << "</p>\n<img src=\"" << e.file
         << "\" alt=\"" << HtmlEscape(e.heading) << "\">\n";
  html << "<p>Full numbers: <a href=\"../run.json\">run.json</a>.</p>\n</body></html>\n";
  result.index_html = report_dir / "index.html";
  WriteTextFileAtomically(result.index_html, html.str());
  return result;
}

}  // namespace obscura
