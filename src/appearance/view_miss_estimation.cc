// SPDX-License-Identifier: Apache-2.0
/// @file view_miss_estimation.cc
/// @brief EM estimate of the per-view miss probabilities of robust fusion (view_miss_estimation.h).
#include "obscura/appearance/view_miss_estimation.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace obscura {

double ViewMissEstimationOptions::SpacingFor(const VolumeSpec& volume) const {
  const double points = volume.VolumeM3() / (sample_spacing_m * sample_spacing_m * sample_spacing_m);
  if (!(points > static_cast<double>(max_sample_points))) return sample_spacing_m;
  return std::cbrt(volume.VolumeM3() / static_cast<double>(max_sample_points));
}

bool ViewMissEstimationOptions::Check(std::string* error) const {
  std::ostringstream msg;
  if (!(sample_spacing_m > 0)) msg << "sample_spacing_m must be > 0; ";
  if (max_sample_points < 1000) msg << "max_sample_points must be >= 1000; ";
  if (!(min_p_view_miss > 0 && min_p_view_miss <= max_p_view_miss && max_p_view_miss < 1))
    msg << "need 0 < min_p_view_miss <= max_p_view_miss < 1; ";
  if (!(initial_p_view_miss >= min_p_view_miss && initial_p_view_miss <= max_p_view_miss))
    msg << "initial_p_view_miss must be in [min_p_view_miss, max_p_view_miss]; ";
  if (max_iterations < 0) msg << "max_iterations must be >= 0; ";
  if (!(tolerance > 0)) msg << "tolerance must be > 0; ";
  if (!(min_support_voxels >= 0)) msg << "min_support_voxels must be >= 0; ";
  if (scale_steps < 0) msg << "scale_steps must be >= 0; ";
  if (!(max_scale > 0)) msg << "max_scale must be > 0; ";
  if (cell_size_px < 1) msg << "cell_size_px must be >= 1; ";
  if (!(cell_prior_voxels > 0)) msg << "cell_prior_voxels must be > 0; ";
  *error = msg.str();
  return error->empty();
}

namespace {
constexpr float kNotSeen = 1e30f;  // marks a view that does not see the sample voxel

/// One view's term of the robust hull at a voxel: hidden by a known occluder with probability h,
/// else missing with probability ε, else seen (e^{E - c}; exp_ec).
double HullViewTerm(double h, double eps, double exp_ec) {
  return std::log(h + (1.0 - h) * (eps + (1.0 - eps) * exp_ec));
}

/// The Beta prior mean of every image cell from its neighbourhood (hierarchical shrinkage): the
/// cells' sums are pooled 2 x 2 into ever coarser cells up to the whole view, whose rate has the
/// prior `view_eps`; going back down, each cell's rate is its own sums shrunk towards its parent's
/// rate with `a` prior voxels. Returns, per finest cell, its parent's rate: a cell with little
/// support takes the rate of the image region around it (an occluder covers a region of the view)
/// instead of the view's overall rate. With no support anywhere every entry is view_eps.
cv::Mat CellPriorFromCoarserCells(const cv::Mat& num, const cv::Mat& den, double view_eps, double a, double lo,
                                  double hi) {
  std::vector<cv::Mat> nums = {num}, dens = {den};
  while (nums.back().rows > 1 || nums.back().cols > 1) {
    const cv::Mat& n0 = nums.back();
    const cv::Mat& d0 = dens.back();
    cv::Mat n1((n0.rows + 1) / 2, (n0.cols + 1) / 2, CV_64FC1, cv::Scalar(0.0)), d1 = n1.clone();
    for (int y = 0; y < n0.rows; ++y)
      for (int x = 0; x < n0.cols; ++x) {
        n1.at<double>(y / 2, x / 2) += n0.at<double>(y, x);
        d1.at<double>(y / 2, x / 2) += d0.at<double>(y, x);
      }
    nums.push_back(n1);
    dens.push_back(d1);
  }
  // Top-down: the rate of level L's cells, given their parents' (level L + 1) rates.
  cv::Mat parent(1, 1, CV_64FC1, cv::Scalar(view_eps));
  for (int level = static_cast<int>(nums.size()) - 1; level >= 1; --level) {
    const cv::Mat& n = nums[level];
    const cv::Mat& d = dens[level];
    cv::Mat rate(n.size(), CV_64FC1);
    for (int y = 0; y < n.rows; ++y)
      for (int x = 0; x < n.cols; ++x) {
        const double prior = level + 1 < static_cast<int>(nums.size()) ? parent.at<double>(y / 2, x / 2) : view_eps;
        rate.at<double>(y, x) = std::clamp((n.at<double>(y, x) + a * prior) / (d.at<double>(y, x) + a), lo, hi);
      }
    parent = rate;
  }
  cv::Mat out(num.size(), CV_64FC1);
  for (int y = 0; y < num.rows; ++y)
    for (int x = 0; x < num.cols; ++x) out.at<double>(y, x) = nums.size() > 1 ? parent.at<double>(y / 2, x / 2) : view_eps;
  return out;
}
}  // namespace

double KnownOcclusionMaps::HiddenProbability(const Camera& camera, const Eigen::Vector3d& p_in_world, int u,
                                             int v) const {
  if (Empty() || u < 0 || v < 0 || u >= front_depth_m.cols || v >= front_depth_m.rows) return 0.0;
  const double depth = camera.PointInCamera(p_in_world).z();
  if (!(depth > front_depth_m.at<float>(v, u))) return 0.0;
  return std::clamp(static_cast<double>(p_front.at<float>(v, u)), 0.0, 1.0);
}

ViewMissEstimate EstimateViewMiss(const std::vector<Camera>& cameras, const VolumeSpec& volume,
                                  const std::vector<std::vector<cv::Mat>>& evidence,
                                  const SilhouetteSensorOptions& sensor,
                                  const ViewMissEstimationOptions& options,
                                  const std::vector<KnownOcclusionMaps>& known) {
  const int n = static_cast<int>(cameras.size());
  const double c = std::log(sensor.p_detect / (1.0 - sensor.p_detect));
  const double prior_logit = std::log(sensor.p_object_prior / (1.0 - sensor.p_object_prior)) + c;
  bool any_known = false;
  for (const KnownOcclusionMaps& k : known) any_known = any_known || !k.Empty();
  if (any_known && static_cast<int>(known.size()) != n)
    throw std::invalid_argument("EstimateViewMiss: " + std::to_string(known.size()) + " known-occlusion entries for " +
                                std::to_string(n) + " views");
  ViewMissEstimate out;
  for (const KnownOcclusionMaps& k : known) out.known_occluder_views += k.Empty() ? 0 : 1;
  out.p_view_miss.assign(n, options.initial_p_view_miss);
  out.support.assign(n, 0.0);
  // Sample voxels: keep those that at least half of the views seeing them call foreground
  // (E_i > 0). Any other voxel has p < 0.5 for every ε_i <= 0.5 of a view that misses, and carries
  // no information about how often views miss objects; dropping them keeps EM small.
  std::vector<float> rows;  // n values per kept voxel: E_i, or kNotSeen
  std::vector<int> cells;   // n values per kept voxel: the image cell of its projection in view i
  std::vector<int> pixels;  // n values per kept voxel: v * width + u of its projection in view i
  std::vector<float> hidden;  // n values per kept voxel (only with `known`): h, hidden by a known occluder
  std::vector<Eigen::Vector3f> centers;
  std::vector<int> sample_frame;
  // Sample lattice: spacing sample_spacing_m where the volume is small enough (every point is
  // visited). Larger volumes (max_sample_points) are scanned at the coarse spacing SpacingFor() and
  // refined at sample_spacing_m only around what the coarse scan finds (region growing over the
  // coarse cells), so that people are sampled at a limb's width in any volume: at 15 cm, courtyard's
  // legs fall between the lattice points, and their misses were never counted.
  const double coarse = options.SpacingFor(volume);
  const int refine = coarse > options.sample_spacing_m * (1 + 1e-9)
                         ? static_cast<int>(std::ceil(coarse / options.sample_spacing_m - 1e-9))
                         : 1;
  const double h = coarse / refine;  // spacing of the stored samples
  const int cs = options.cell_size_px;
  const Eigen::Vector3d lo = volume.min_m, hi = volume.max_m;
  std::vector<cv::Size> grid(n);
  for (int i = 0; i < n; ++i)
    grid[i] = cv::Size((cameras[i].image_width + cs - 1) / cs, (cameras[i].image_height + cs - 1) / cs);
  std::vector<float> e(n), hid(n, 0.0f);
  std::vector<int> cell(n), pixel(n);
  // Evaluates the sample point p of frame f; keeps it (returns true) when at least half of the
  // views that see it call it foreground. store = false: the test only.
  auto visit = [&](const std::vector<cv::Mat>& frame, size_t f, const Eigen::Vector3d& p, bool store) {
    int seen = 0, fg = 0;
    for (int i = 0; i < n; ++i) {
      e[i] = kNotSeen;
      cell[i] = 0;
      hid[i] = 0.0f;
      Eigen::Vector2d px;
      if (!cameras[i].Project(p, &px)) continue;
      const int u = static_cast<int>(std::floor(px.x() + 0.5)), v = static_cast<int>(std::floor(px.y() + 0.5));
      const cv::Mat& m = frame[i];
      if (u < 0 || v < 0 || u >= m.cols || v >= m.rows) continue;
      e[i] = std::clamp(m.at<float>(v, u), static_cast<float>(-c), static_cast<float>(c));
      pixel[i] = v * m.cols + u;
      cell[i] = std::min(v / cs, grid[i].height - 1) * grid[i].width + std::min(u / cs, grid[i].width - 1);
      if (any_known) {
        hid[i] = static_cast<float>(known[i].HiddenProbability(cameras[i], p, u, v));
        if (hid[i] >= kHiddenViewMinPFront) continue;  // a hidden view does not see p
      }
      ++seen;
      fg += e[i] > 0;
    }
    const bool keep = seen >= 2 && 2 * fg >= seen;
    if (keep && store) {
      if (any_known) hidden.insert(hidden.end(), hid.begin(), hid.end());
      rows.insert(rows.end(), e.begin(), e.end());
      cells.insert(cells.end(), cell.begin(), cell.end());
      pixels.insert(pixels.end(), pixel.begin(), pixel.end());
      centers.emplace_back(p.cast<float>());
      sample_frame.push_back(static_cast<int>(f));
    }
    return keep;
  };
  // Coarse cells (index space of the coarse lattice).
  const int nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / coarse - 1e-9)));
  const int ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / coarse - 1e-9)));
  const int nz = std::max(1, static_cast<int>(std::ceil((hi.z() - lo.z()) / coarse - 1e-9)));
  for (size_t f = 0; f < evidence.size(); ++f) {
    const auto& frame = evidence[f];
    if (static_cast<int>(frame.size()) != n) continue;
    if (refine == 1) {
      for (double z = lo.z() + h / 2; z < hi.z(); z += h)
        for (double y = lo.y() + h / 2; y < hi.y(); y += h)
          for (double x = lo.x() + h / 2; x < hi.x(); x += h) visit(frame, f, Eigen::Vector3d(x, y, z), true);
      continue;
    }
    // Seeds: coarse cells whose centre passes the test; then breadth-first over the 26-neighbours
    // of every cell whose refinement kept a sample (a person is a connected set of cells). At most
    // max_sample_points fine points per frame (the cost bound of the coarse scan).
    std::vector<char> queued(static_cast<size_t>(nx) * ny * nz, 0);
    std::vector<long> queue;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const Eigen::Vector3d p = lo + coarse * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
          if (p.x() < hi.x() && p.y() < hi.y() && p.z() < hi.z() && visit(frame, f, p, false)) {
            const long id = (static_cast<long>(k) * ny + j) * nx + i;
            queued[id] = 1;
            queue.push_back(id);
          }
        }
    long fine_points = 0;
    for (size_t q = 0; q < queue.size() && fine_points < options.max_sample_points; ++q) {
      const long id = queue[q];
      const int i = static_cast<int>(id % nx), j = static_cast<int>((id / nx) % ny), k = static_cast<int>(id / (static_cast<long>(nx) * ny));
      bool any = false;
      for (int c_z = 0; c_z < refine; ++c_z)
        for (int c_y = 0; c_y < refine; ++c_y)
          for (int c_x = 0; c_x < refine; ++c_x) {
            const Eigen::Vector3d p = lo + coarse * Eigen::Vector3d(i, j, k) + h * Eigen::Vector3d(c_x + 0.5, c_y + 0.5, c_z + 0.5);
            if (p.x() >= hi.x() || p.y() >= hi.y() || p.z() >= hi.z()) continue;
            ++fine_points;
            any = visit(frame, f, p, true) || any;
          }
      if (!any) continue;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int a = i + dx, b = j + dy, d = k + dz;
            if (a < 0 || b < 0 || d < 0 || a >= nx || b >= ny || d >= nz) continue;
            const long nb = (static_cast<long>(d) * ny + b) * nx + a;
            if (!queued[nb]) queued[nb] = 1, queue.push_back(nb);
          }
    }
  }
  const long count = static_cast<long>(rows.size()) / std::max(n, 1);
  const bool any_hidden = std::any_of(hidden.begin(), hidden.end(), [](float v) { return v > 0.0f; });
  out.sample_voxels = count;
  std::vector<cv::Mat> cell_eps(n), cell_num(n), cell_den(n);
  for (int i = 0; i < n; ++i) {
    cell_eps[i] = cv::Mat(grid[i], CV_64FC1, cv::Scalar(options.initial_p_view_miss));
    cell_num[i] = cv::Mat(grid[i], CV_64FC1);
    cell_den[i] = cv::Mat(grid[i], CV_64FC1);
  }
  std::vector<double> exp_e(rows.size()), exp_ec(rows.size());
  for (size_t k = 0; k < rows.size(); ++k)
    if (rows[k] != kNotSeen) exp_e[k] = std::exp(rows[k]), exp_ec[k] = std::exp(rows[k] - c);
  std::vector<double> term(n), eps(n);
  for (int it = 0; it < options.max_iterations; ++it) {
    for (int i = 0; i < n; ++i) cell_num[i].setTo(0.0), cell_den[i].setTo(0.0);
    for (long x = 0; x < count; ++x) {
      const size_t base = static_cast<size_t>(x) * n;
      double logit = prior_logit;  // E-step: the robust fusion of the hull, per-view, per-cell ε
      for (int i = 0; i < n; ++i) {
        eps[i] = reinterpret_cast<const double*>(cell_eps[i].data)[cells[base + i]];
        const double h = any_known ? hidden[base + i] : 0.0;  // the hull's term behind a known occluder
        term[i] = rows[base + i] != kNotSeen ? HullViewTerm(h, eps[i], exp_ec[base + i]) : 0.0;
        logit += term[i];
      }
      for (int i = 0; i < n; ++i) {
        if (rows[base + i] == kNotSeen) continue;
        // Leave-one-out: is x occupied according to the other views? Weighting view i's misses by
        // its own fused posterior would drop exactly the voxels it misses (the estimate then
        // collapses towards consistent fusion whatever the data).
        const double p = 1.0 / (1.0 + std::exp(-(logit - term[i])));
        // Components hidden (h), missing ((1 - h) ε) and seen ((1 - h)(1 - ε) e^E), in units of 𝒫_∅:
        // ε is the miss rate among the unhidden ones (M-step: Σ p r_miss / Σ p (1 - r_hid)).
        const double h = any_known ? hidden[base + i] : 0.0;
        const double d = h + (1.0 - h) * (eps[i] + (1.0 - eps[i]) * exp_e[base + i]);
        const double r_miss = (1.0 - h) * eps[i] / d, r_unhidden = 1.0 - h / d;
        reinterpret_cast<double*>(cell_num[i].data)[cells[base + i]] += p * r_miss;
        reinterpret_cast<double*>(cell_den[i].data)[cells[base + i]] += p * r_unhidden;
      }
    }
    double moved = 0.0;
    for (int i = 0; i < n; ++i) {  // M-step: the view's rate, then each cell shrunk towards it
      const double num = cv::sum(cell_num[i])[0], den = cv::sum(cell_den[i])[0];
      out.support[i] = den;
      if (den >= options.min_support_voxels)
        out.p_view_miss[i] = std::clamp(num / den, options.min_p_view_miss, options.max_p_view_miss);
      const double a = options.cell_prior_voxels, g = out.p_view_miss[i];
      // Where a known occluder hides some sample the flat prior is kept (session 8: with the hierarchical one the
      // unknown occluder's rate in AKnownOccluderExplainsItsMissesAndAnUnknownOneRaisesEpsilon
      // fell from 0.67 to 0.17; not yet understood).
      const cv::Mat prior = options.hierarchical_cell_prior && !any_hidden
                                ? CellPriorFromCoarserCells(cell_num[i], cell_den[i], g, a, options.min_p_view_miss,
                                                            options.max_p_view_miss)
                                : cv::Mat(cell_eps[i].size(), CV_64FC1, cv::Scalar(g));
      for (int k = 0; k < static_cast<int>(cell_eps[i].total()); ++k) {
        double& ce = reinterpret_cast<double*>(cell_eps[i].data)[k];
        const double next = std::clamp((reinterpret_cast<const double*>(cell_num[i].data)[k] +
                                        a * reinterpret_cast<const double*>(prior.data)[k]) /
                                           (reinterpret_cast<const double*>(cell_den[i].data)[k] + a),
                                       options.min_p_view_miss, options.max_p_view_miss);
        moved = std::max(moved, std::abs(next - ce));
        ce = next;
      }
    }
    out.iterations = it + 1;
    if (moved < options.tolerance) break;
  }
  // Which strength of the outlier model explains the views best? The voxel model above cannot
  // tell a view that misses a person (an occluder: keep the voxel) from a view that correctly
  // sees background through a ghost (carve it): both are "the others agree, view i says ∅". The
  // image can: a ghost adds no pixel that the true voxels do not already explain, a missed person
  // does. So ε is scaled by λ in {0, 1/4, ..., 1} (λ = 0: consistent fusion), every sample frame's
  // fused p >= 0.5 set is reprojected into every view (each sample voxel as a square of its
  // projected size), and the λ with the best mean per-view IoU against the pixel decisions
  // (E_i > 0) is kept (silhouette consistency, the visual hull's own criterion).
  const int steps = options.scale_steps;
  std::vector<std::vector<char>> occupied(steps + 1, std::vector<char>(count, 0));
  for (int s_i = 0; s_i <= steps; ++s_i) {
    const double lambda = steps > 0 ? options.max_scale * s_i / steps : 1.0;
    for (long x = 0; x < count; ++x) {
      const size_t base = static_cast<size_t>(x) * n;
      double logit = prior_logit;
      for (int i = 0; i < n; ++i) {
        if (rows[base + i] == kNotSeen) continue;
        const double ep = std::clamp(lambda * reinterpret_cast<const double*>(cell_eps[i].data)[cells[base + i]],
                                     options.min_p_view_miss, options.max_p_view_miss);
        const double h = any_known ? hidden[base + i] : 0.0;
        logit += HullViewTerm(h, ep, exp_ec[base + i]);
      }
      occupied[s_i][x] = logit > 0;
    }
  }
  // Projected half-size of every voxel that any λ keeps (occupancy grows with λ).
  std::vector<unsigned char> half(rows.size(), 0);
  for (long x = 0; x < count; ++x) {
    if (!occupied[steps][x]) continue;
    const Eigen::Vector3d p = centers[x].cast<double>();
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(x) * n + i;
      if (rows[k] == kNotSeen) continue;
      Eigen::Vector2d p0, pa;
      if (!cameras[i].Project(p, &p0)) continue;
      double r = 0.0;
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3d q = p;
        q[a] += h / 2;
        if (cameras[i].Project(q, &pa)) r = std::max(r, (pa - p0).norm());
      }
      half[k] = static_cast<unsigned char>(std::min(std::floor(r), 255.0));
    }
  }
  // Sample voxels are stored frame after frame: [frame_begin[f], frame_begin[f + 1]) are frame f's.
  std::vector<long> frame_begin(evidence.size() + 1, count);
  for (long x = count - 1; x >= 0; --x) frame_begin[sample_frame[x]] = x;
  for (long f = static_cast<long>(evidence.size()) - 1; f >= 0; --f)
    frame_begin[f] = std::min(frame_begin[f], frame_begin[f + 1]);
  out.scale_scores.assign(steps + 1, 0.0);
  // Per λ and view: pixels painted, decided foreground, both, and all (the sensor rates below).
  std::vector<std::vector<ViewPixelAgreement>> agreement(steps + 1, std::vector<ViewPixelAgreement>(n));
  for (int s_i = 0; s_i <= steps; ++s_i) {
    std::vector<double> inter(n, 0.0), uni(n, 0.0);
    for (size_t f = 0; f < evidence.size(); ++f) {
      if (static_cast<int>(evidence[f].size()) != n) continue;
      for (int i = 0; i < n; ++i) {
        const cv::Mat& m = evidence[f][i];
        cv::Mat painted(m.size(), CV_8UC1, cv::Scalar(0));
        for (long x = frame_begin[f]; x < frame_begin[f + 1]; ++x) {
          const size_t k = static_cast<size_t>(x) * n + i;
          if (!occupied[s_i][x] || rows[k] == kNotSeen) continue;
          if (any_known && hidden[k] >= kHiddenViewMinPFront) continue;  // explains no pixel of view i
          const int u = pixels[k] % m.cols, v = pixels[k] / m.cols, r = half[k];
          cv::rectangle(painted, cv::Point(u - r, v - r), cv::Point(u + r, v + r), cv::Scalar(255), cv::FILLED);
        }
        const cv::Mat decided = m > 0.0f;
        const long both = cv::countNonZero(painted & decided);
        inter[i] += both;
        uni[i] += cv::countNonZero(painted | decided);
        ViewPixelAgreement& a = agreement[s_i][i];
        a.painted_foreground += both;
        a.painted += cv::countNonZero(painted);
        a.decided_foreground += cv::countNonZero(decided);
        a.pixels += static_cast<long>(m.total());
      }
    }
    double score = 0.0;
    int views = 0;
    for (int i = 0; i < n; ++i)
      if (uni[i] > 0) score += inter[i] / uni[i], ++views;
    out.scale_scores[s_i] = views > 0 ? score / views : 0.0;
  }
  out.p_view_miss_em = out.p_view_miss;
  int best = steps;
  for (int s_i = 0; s_i <= steps; ++s_i)
    if (out.scale_scores[s_i] > out.scale_scores[best]) best = s_i;
  out.scale = steps > 0 ? options.max_scale * best / steps : 1.0;
  out.agreement = agreement[best];
  for (int i = 0; i < n; ++i) {
    cell_eps[i] = cv::max(cv::min(cell_eps[i] * out.scale, options.max_p_view_miss), options.min_p_view_miss);
    out.p_view_miss[i] = std::clamp(out.p_view_miss[i] * out.scale, options.min_p_view_miss, options.max_p_view_miss);
  }
  out.cell_size_px = cs;
  out.p_view_miss_cells.resize(n);
  for (int i = 0; i < n; ++i) cell_eps[i].convertTo(out.p_view_miss_cells[i], CV_32FC1);
  return out;
}

double ViewPixelAgreement::DetectionRate() const {
  return (painted_foreground + 1.0) / (painted + 2.0);
}

double ViewPixelAgreement::FalseAlarmRate() const {
  const double free_foreground = static_cast<double>(decided_foreground - painted_foreground);
  const double free = static_cast<double>(pixels - painted);
  return (free_foreground + 1.0) / (free + 2.0);
}

cv::Mat ViewMissPixelMap(const cv::Mat& cells, int cell_size_px, cv::Size image_size) {
  CV_Assert(cells.type() == CV_32FC1 && cell_size_px >= 1);
  cv::Mat out(image_size, CV_32FC1);
  for (int v = 0; v < image_size.height; ++v) {
    const double cy = std::clamp((v + 0.5) / cell_size_px - 0.5, 0.0, cells.rows - 1.0);
    const int y0 = static_cast<int>(cy), y1 = std::min(y0 + 1, cells.rows - 1);
    const double wy = cy - y0;
    float* dst = out.ptr<float>(v);
    for (int u = 0; u < image_size.width; ++u) {
      const double cx = std::clamp((u + 0.5) / cell_size_px - 0.5, 0.0, cells.cols - 1.0);
      const int x0 = static_cast<int>(cx), x1 = std::min(x0 + 1, cells.cols - 1);
      const double wx = cx - x0;
      dst[u] = static_cast<float>((1 - wy) * ((1 - wx) * cells.at<float>(y0, x0) + wx * cells.at<float>(y0, x1)) +
                                  wy * ((1 - wx) * cells.at<float>(y1, x0) + wx * cells.at<float>(y1, x1)));
    }
  }
  return out;
}

cv::Mat RobustEvidenceWithViewMiss(const cv::Mat& independent_evidence, const cv::Mat& p_view_miss_pixels,
                                   double p_detect) {
  CV_Assert(independent_evidence.type() == CV_32FC1 && p_view_miss_pixels.type() == CV_32FC1 &&
            independent_evidence.size() == p_view_miss_pixels.size());
  const float c = static_cast<float>(std::log(p_detect / (1.0 - p_detect)));
  cv::Mat out(independent_evidence.size(), CV_32FC1);
  cv::parallel_for_(cv::Range(0, out.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const float* e = independent_evidence.ptr<float>(y);
      const float* eps = p_view_miss_pixels.ptr<float>(y);
      float* dst = out.ptr<float>(y);
      for (int x = 0; x < out.cols; ++x)  // Sect. 3.1.6 form, RobustViewTerm with a per-pixel ε
        dst[x] = std::log(eps[x] + (1.0f - eps[x]) * std::exp(e[x] - c));
    }
  });
  return out;
}

cv::Mat IndependentEvidenceWithViewMiss(const cv::Mat& robust_evidence, const cv::Mat& p_view_miss_pixels,
                                        double p_detect) {
  CV_Assert(robust_evidence.type() == CV_32FC1 && p_view_miss_pixels.type() == CV_32FC1 &&
            robust_evidence.size() == p_view_miss_pixels.size());
  const double c = std::log(p_detect / (1.0 - p_detect));
  cv::Mat out(robust_evidence.size(), CV_32FC1);
  cv::parallel_for_(cv::Range(0, out.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const float* r = robust_evidence.ptr<float>(y);
      const float* eps = p_view_miss_pixels.ptr<float>(y);
      float* dst = out.ptr<float>(y);
      for (int x = 0; x < out.cols; ++x) {
        const double e = eps[x];
        const double v = (std::exp(static_cast<double>(r[x])) - e) / (1.0 - e);  // e^{E - c}
        dst[x] = static_cast<float>(v > 0 ? std::clamp(std::log(v) + c, -c, c) : -c);
      }
    }
  });
  return out;
}

}  // namespace obscura
