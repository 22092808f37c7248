// SPDX-License-Identifier: Apache-2.0
/// @file reliability_diagnosis.cc
/// @brief Per-voxel and per-view figures of the reliability R (see reliability_diagnosis.h).
#include "obscura/occluder/reliability_diagnosis.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace obscura {
namespace {

bool TrueAt(const openvdb::FloatGrid::ConstAccessor& truth, const Eigen::Vector3d& p, double h) {
  const openvdb::Coord ijk(static_cast<int>(std::lround(p.x() / h)), static_cast<int>(std::lround(p.y() / h)),
                           static_cast<int>(std::lround(p.z() / h)));
  return truth.getValue(ijk) > 0.5f;
}

/// Candidate form: the opportunity-weighted mean of the see-through complements, the total
/// opportunity floored at kReliabilityMinViews: Σ o_i (1 - s_i) / max(Σ o_i, floor).
double WeightedReliability(const uint8_t* rho, const uint8_t* sigma, int n, double pd) {
  double num = 0, den = 0;
  for (int i = 0; i < n; ++i) {
    if (rho[i] == 0) continue;
    const double o = std::min(1.0, rho[i] / (255.0 * pd)), st = std::min(1.0, sigma[i] / (255.0 * pd));
    num += o * (1.0 - st);
    den += o;
  }
  return num / std::max(den, static_cast<double>(kReliabilityMinViews));
}

void Count(ReliabilityClassCounts* c, int n_obs, bool occupied, bool reliable, bool reliable_weighted) {
  const int slot = std::min(n_obs, 10) - 1;
  c->reliable_weighted += reliable_weighted;
  ++c->observed;
  ++c->by_views[slot];
  c->occupied += occupied;
  c->reliable += reliable;
  c->reliable_by_views[slot] += reliable;
}

}  // namespace

ReliabilityDiagnosis DiagnoseReliability(const OccluderMap& map, const openvdb::FloatGrid& truth_occluder,
                                         double truth_voxel_m, const OccluderThresholds& thresholds) {
  ReliabilityDiagnosis d;
  const int n = map.num_views();
  const double pd = map.options().model.p_detect, res = map.resolution_m();
  d.p_detect = pd;
  d.views.resize(n);
  std::vector<double> view_sum(n, 0.0), view_full(n, 0.0), view_seen(n, 0.0);
  double opp_sum = 0, low_terms = 0, terms = 0;
  long opp_voxels = 0;
  const openvdb::FloatGrid::ConstAccessor truth = truth_occluder.getConstAccessor();
  map.ForEachVoxelWithViews([&](const Eigen::Vector3i& ijk, const OccluderVoxelState& s, const uint8_t* rho,
                                const uint8_t* sigma) {
    int n_obs = 0;
    for (int i = 0; i < n; ++i) n_obs += rho[i] > 0;
    if (n_obs == 0) return;
    const Eigen::Vector3d centre = ijk.cast<double>() * res;
    const bool on = TrueAt(truth, centre, truth_voxel_m);
    bool near = on;
    for (int dz = -1; dz <= 1 && !near; ++dz)
      for (int dy = -1; dy <= 1 && !near; ++dy)
        for (int dx = -1; dx <= 1 && !near; ++dx)
          near = TrueAt(truth, centre + res * Eigen::Vector3d(dx, dy, dz), truth_voxel_m);
    const bool occupied = s.p_occluder > thresholds.p_threshold;
    const bool reliable = occupied && s.reliability > thresholds.reliability_min;
    const bool reliable_weighted =
        occupied && WeightedReliability(rho, sigma, n, pd) > thresholds.reliability_min;
    Count(on ? &d.on_truth : near ? &d.near_truth : &d.far_from_truth, n_obs, occupied, reliable, reliable_weighted);
    if (std::getenv("OBSCURA_DIAG_VARIANTS") && occupied) {
      // Candidate forms over floors 3..6 and the distance of the far ones (development aid).
      double num = 0, den = 0;
      for (int i = 0; i < n; ++i) {
        if (rho[i] == 0) continue;
        const double o = std::min(1.0, rho[i] / (255.0 * pd)), st = std::min(1.0, sigma[i] / (255.0 * pd));
        num += o * (1.0 - st);
        den += o;
      }
      int dist = 0;
      if (!near) {
        dist = 99;
        for (int r = 2; r <= 5 && dist == 99; ++r)
          for (int dz = -r; dz <= r && dist == 99; ++dz)
            for (int dy = -r; dy <= r && dist == 99; ++dy)
              for (int dx = -r; dx <= r && dist == 99; ++dx)
                if (TrueAt(truth, centre + res * Eigen::Vector3d(dx, dy, dz), truth_voxel_m)) dist = r;
      }
      // Strong-view variant: only views with o_i >= t count (t = 0.3, 0.5, 0.7 for e = 0, 1, 2).
      const char* mode = std::getenv("OBSCURA_DIAG_VARIANTS");
      const bool strong_mode = mode && mode[0] == 's';
      for (int k = 3; k <= 6; ++k)
        for (int e = 0; e < 3; ++e) {
          const double evidence_min = e == 0 ? 0.0 : e == 1 ? 4.0 : 8.0;
          bool ok = num / std::max(den, double(k)) > thresholds.reliability_min && s.evidence_log_odds > evidence_min;
          if (strong_mode) {
            const double t = e == 0 ? 0.3 : e == 1 ? 0.5 : 0.7;
            double sn = 0;
            int sc = 0;
            for (int i = 0; i < n; ++i) {
              const double o = std::min(1.0, rho[i] / (255.0 * pd)), st = std::min(1.0, sigma[i] / (255.0 * pd));
              if (rho[i] == 0 || o < t) continue;
              ++sc;
              sn += 1.0 - st;
            }
            ok = sn / std::max(sc, k) > thresholds.reliability_min;
          }
          if (ok) {
            auto& v = d.variants[(k - 3) * 3 + e];
            (on ? v[0] : near ? v[1] : v[2]) += 1;
            if (!near) v[std::min(dist, 6) + 1] += 1;
          }
        }
    }
    if (!on) return;
    for (int i = 0; i < n; ++i) {
      if (rho[i] == 0) continue;
      const double o = std::min(1.0, rho[i] / (255.0 * pd));
      ++d.views[i].observed;
      view_sum[i] += o;
      view_full[i] += o >= 0.95;
      view_seen[i] += sigma[i] > 0.5 * 255.0 * pd;
    }
    if (!occupied || reliable) return;
    if (n_obs < kReliabilityMinViews) {
      ++d.unreliable_few_views;
      return;
    }
    double opp = 0;
    bool any_seen = false;
    for (int i = 0; i < n; ++i) {
      if (rho[i] == 0) continue;
      const double o = std::min(1.0, rho[i] / (255.0 * pd));
      opp += o;
      low_terms += o < 0.8;
      ++terms;
      any_seen = any_seen || sigma[i] > 0.5 * 255.0 * pd;
    }
    opp_sum += opp / n_obs;
    ++opp_voxels;
    if (any_seen) ++d.unreliable_see_through;
    else ++d.unreliable_opportunity;
  });
  for (int i = 0; i < n; ++i) {
    const double k = std::max<long>(1, d.views[i].observed);
    d.views[i].mean_opportunity = view_sum[i] / k;
    d.views[i].full_share = view_full[i] / k;
    d.views[i].seen_through_share = view_seen[i] / k;
  }
  d.unreliable_mean_opportunity = opp_voxels > 0 ? opp_sum / opp_voxels : 0;
  d.unreliable_low_term_share = terms > 0 ? low_terms / terms : 0;
  return d;
}

std::string ToText(const ReliabilityDiagnosis& d) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(3);
  auto row = [&](const char* name, const ReliabilityClassCounts& c) {
    out << name << ": observed " << c.observed << ", occupied " << c.occupied << ", reliable " << c.reliable
        << " (opportunity-weighted R: " << c.reliable_weighted << ")"
        << "\n    by n_obs (observed/reliable):";
    for (int k = 0; k < 10; ++k)
      if (c.by_views[k] > 0) out << " " << k + 1 << (k == 9 ? "+" : "") << ":" << c.by_views[k] << "/" << c.reliable_by_views[k];
    out << "\n";
  };
  row("on the true occluder", d.on_truth);
  row("within one voxel    ", d.near_truth);
  row("farther             ", d.far_from_truth);
  out << "true, occupied, unreliable: n_obs below " << kReliabilityMinViews << ": " << d.unreliable_few_views
      << "; opportunity terms too low: " << d.unreliable_opportunity << "; seen through: " << d.unreliable_see_through
      << "\n    (n_obs >= floor: mean opportunity " << d.unreliable_mean_opportunity << ", terms < 0.8: "
      << d.unreliable_low_term_share << ")\n";
  if (std::getenv("OBSCURA_DIAG_VARIANTS"))
    for (int k = 3; k <= 6; ++k)
      for (int e = 0; e < 3; ++e) {
        const auto& v = d.variants[(k - 3) * 3 + e];
        out << "  weighted R, floor " << k << ", log-odds > " << (e * 4) << ": on " << v[0] << ", near " << v[1]
            << ", far " << v[2] << " (at 2/3/4/5/more voxels: " << v[3] << "/" << v[4] << "/" << v[5] << "/" << v[6]
            << "/" << v[7] + v[8] << ")\n";
      }
  out << "per view (true observed voxels): observed / mean min(1, rho/P_d) / share >= 0.95 / seen-through share\n";
  for (size_t i = 0; i < d.views.size(); ++i)
    out << "  view " << i << ": " << d.views[i].observed << " / " << d.views[i].mean_opportunity << " / "
        << d.views[i].full_share << " / " << d.views[i].seen_through_share << "\n";
  return out.str();
}

}  // namespace obscura
