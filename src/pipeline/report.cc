// SPDX-License-Identifier: Apache-2.0
/// @file report.cc
/// @brief Contact sheet + index.html of a run (see report.h).
#include "obscura/pipeline/report.h"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "obscura/core/atomic_file.h"
#include "obscura/pipeline/reprojection.h"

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

}  // namespace

ReportResult WriteReport(const fs::path& report_dir, const std::vector<Camera>& cameras, const ReportInput& input,
                         const ReportOptions& options) {
  ReportResult result;
  std::vector<ContactSheetCell> cells;
  for (const ReportFrame& f : input.frames) {
    const std::vector<cv::Mat> reprojected = ReprojectOccupancy(*f.p_object, options.threshold, cameras);
    ReprojectionRecord rec;
    rec.frame = f.frame;
    for (size_t v = 0; v < cameras.size(); ++v) {
      const double iou = MaskIoU(reprojected[v], f.reference[v]);
      rec.iou_per_view.push_back(iou);
      rec.coverage_per_view.push_back(MaskCoverage(reprojected[v], f.reference[v]));
      ContactSheetCell cell;
      cell.image_bgr = f.images[v];
      cell.silhouette = reprojected[v];
      cell.caption = "frame " + std::to_string(f.frame) + "  " + cameras[v].name + "  IoU " + Fixed(iou, 3);
      cells.push_back(std::move(cell));
    }
    result.reprojection.push_back(std::move(rec));
  }
  const cv::Mat sheet = RenderContactSheet(cells, options.sheet);
  result.contact_sheet = report_dir / "contact_sheet.png";
  WriteFileAtomically(result.contact_sheet, [&](const fs::path& tmp) {
    if (!cv::imwrite(tmp.string(), sheet)) throw std::runtime_error("cannot write " + tmp.string());
  });

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Obscura report: "
       << HtmlEscape(input.title) << "</title>\n<style>body{font-family:sans-serif;background:#202020;color:#ddd}"
       << "table{border-collapse:collapse}td,th{border:1px solid #555;padding:2px 6px;text-align:right}"
       << "img{max-width:100%}</style></head><body>\n<h1>" << HtmlEscape(input.title) << "</h1>\n"
       << "<p>Reconstruction (p &ge; " << Fixed(options.threshold, 2)
       << ") reprojected on the camera images: tinted fill and contour. IoU against "
       << (input.reference == "masks" ? "the given masks" : "the per-pixel foreground decision (evidence &gt; 0)")
       << ".</p>\n<img src=\"contact_sheet.png\" alt=\"contact sheet\">\n<h2>Reprojection IoU per view</h2>\n"
       << "<table><tr><th>frame</th>";
  for (const auto& name : input.camera_names) html << "<th>" << HtmlEscape(name) << "</th>";
  html << "</tr>\n";
  for (const auto& rec : result.reprojection) {
    html << "<tr><td>" << rec.frame << "</td>";
    for (double iou : rec.iou_per_view) html << "<td>" << Fixed(iou, 3) << "</td>";
    html << "</tr>\n";
  }
  html << "</table>\n<p>Full numbers: <a href=\"../run.json\">run.json</a>.</p>\n</body></html>\n";
  result.index_html = report_dir / "index.html";
  WriteTextFileAtomically(result.index_html, html.str());
  return result;
}

}  // namespace obscura
