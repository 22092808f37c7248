// SPDX-License-Identifier: Apache-2.0
/// @file probabilistic_hull.cc
/// @brief Coarse-to-fine evaluation of the probabilistic visual hull (eq. 24) into a sparse
///        FloatGrid, and the dense oracle (see probabilistic_hull.h and docs/volume.md).
#include "obscura/volume/probabilistic_hull.h"

#include <openvdb/tools/Prune.h>
#include <openvdb/tree/LeafManager.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <memory>
#include <string>
#include <stdexcept>
#include <vector>

#include "obscura/core/error.h"
#include "obscura/core/options_error.h"
#include "volume/projected_view.h"

namespace obscura {
namespace {

using volume_internal::ProjectedView;
using LeafT = openvdb::FloatTree::LeafNodeType;

constexpr int kLeafDim = 8;          // voxels per axis of a VDB leaf
constexpr int kMinBoundedCell = 4;   // smaller cells are evaluated exactly (a 4^3 block)
constexpr double kBoundMargin = 1e-6;  // log-odds slack for floating-point summation order
constexpr size_t kMaxViewsForPruning = 256;  // per-voxel early drop needs a small stack array

inline int FloorDiv(int a, int b) { return (a >= 0) ? a / b : -((-a + b - 1) / b); }
inline int LeafOffset(int i, int j, int k) { return ((i & 7) << 6) | ((j & 7) << 3) | (k & 7); }
inline double Sigmoid(double l) { return 1.0 / (1.0 + std::exp(-l)); }
inline double Logit(double p) { return std::log(p) - std::log1p(-p); }

struct Box {
  Eigen::Vector3i lo, hi;  // inclusive voxel indices
  bool Empty() const { return (hi.array() < lo.array()).any(); }
  long Voxels() const {
    return Empty() ? 0 : static_cast<long>(hi.x() - lo.x() + 1) * (hi.y() - lo.y() + 1) * (hi.z() - lo.z() + 1);
  }
};

Box Intersect(const Box& a, const Box& b) { return {a.lo.cwiseMax(b.lo), a.hi.cwiseMin(b.hi)}; }

/// Sorts the view indices order[0, m) by decreasing bound width hi[v] - lo[v] (insertion sort: m is
/// small; ties keep view order, so the result is deterministic).
template <typename Index>
void SortByDecreasingWidth(const double* lo, const double* hi, Index* order, size_t m) {
  for (size_t a = 1; a < m; ++a) {
    const Index v = order[a];
    const double w = hi[v] - lo[v];
    size_t b = a;
    for (; b > 0 && hi[order[b - 1]] - lo[order[b - 1]] < w; --b) order[b] = order[b - 1];
    order[b] = v;
  }
}

enum class Decision : uint8_t { kEmpty, kTile, kSplit };

class HullEvaluator {
 public:
  HullEvaluator(const std::vector<ProjectedView>& views, const HullOptions& options)
      : views_(views),
        options_(options),
        logit_prior_(Logit(options.p_object_prior) + options.logit_offset),
        logit_min_stored_(Logit(options.p_min_stored)),
        suffix_global_lo_(views.size() + 1, 0.0),
        suffix_global_hi_(views.size() + 1, 0.0) {
    // Σ over views v.. of each view's global bounds (0 included: unseen voxels), for the early
    // empty decision of Classify.
    for (size_t v = views.size(); v-- > 0;) {
      suffix_global_lo_[v] = suffix_global_lo_[v + 1] + std::min(0.0f, views[v].pyramid().global_min());
      suffix_global_hi_[v] = suffix_global_hi_[v + 1] + std::max(0.0f, views[v].pyramid().global_max());
    }
  }

  /// Bounds of logit p over the voxels of `box` (eq. 24 with per-view min / max of the evidence
  /// over the box's footprint) and the resulting decision; *tile_value for kTile. view_lo / view_hi
  /// receive the per-view bounds. With the bounds of an enclosing cell (parent_lo / parent_hi), a
  /// view that was uniform over the parent is uniform over the box with the same value (no
  /// projection), and the others are intersected with the parent's (both bound the same voxels).
  Decision Classify(const Box& box, const double* parent_lo, const double* parent_hi, double* view_lo,
                    double* view_hi, float* tile_value, double* tile_p_lo = nullptr, double* tile_p_hi = nullptr) const {
    const size_t n = views_.size();
    // Views whose bounds over this box are already known (from the parent-bound pass below).
    bool known[kMaxViewsForPruning];
    const bool parent_pass = parent_lo != nullptr && n <= kMaxViewsForPruning;
    if (parent_pass && ParentBoundEmpty(box, parent_lo, parent_hi, view_lo, view_hi, known, tile_p_lo, tile_p_hi))
      return Decision::kEmpty;
    double lo = logit_prior_, hi = logit_prior_;
    for (size_t v = 0; v < n; ++v) {
      double vlo, vhi;
      if (parent_pass && known[v]) {
        vlo = view_lo[v];
        vhi = view_hi[v];
      } else if (parent_lo && parent_lo[v] == parent_hi[v]) {
        vlo = vhi = parent_lo[v];
      } else {
        views_[v].CellBounds(box.lo, box.hi, &vlo, &vhi);
        if (parent_lo) {
          vlo = std::max(vlo, parent_lo[v]);
          vhi = std::min(vhi, parent_hi[v]);
        }
      }
      lo += vlo;
      hi += vhi;
      view_lo[v] = vlo;
      view_hi[v] = vhi;
      // Early empty decision (eq. 24 bounded with the remaining views' global bounds, which
      // contain every per-cell bound): the cell cannot reach p_min_stored whatever the other views
      // say, so they are not projected. The decision is the one the full sum gives (its upper
      // bound is lower still); the posterior interval reported for leaf collapse uses the global
      // lower bounds of the skipped views, so it is wider, never narrower, than the full one.
      if (hi + suffix_global_hi_[v + 1] + kBoundMargin < logit_min_stored_) {
        if (tile_p_lo) {
          *tile_p_lo = Sigmoid(lo + suffix_global_lo_[v + 1] - kBoundMargin);
          *tile_p_hi = Sigmoid(hi + suffix_global_hi_[v + 1] + kBoundMargin);
        }
        return Decision::kEmpty;
      }
    }
    lo -= kBoundMargin;
    hi += kBoundMargin;
    if (hi < logit_min_stored_) {  // sigmoid(hi) < p_min_stored
      if (tile_p_lo) {  // the posterior interval of an empty cell too (leaf collapse, RefineLeaf)
        *tile_p_lo = Sigmoid(lo);
        *tile_p_hi = Sigmoid(hi);
      }
      return Decision::kEmpty;
    }
    if (lo < 0.0 && hi >= 0.0) return Decision::kSplit;   // would straddle p = 0.5
    const double p_lo = Sigmoid(lo), p_hi = Sigmoid(hi);
    if (p_lo >= options_.p_uncertain_high || p_hi <= options_.p_uncertain_low ||
        p_hi - p_lo <= 2.0 * options_.max_tile_error_p) {
      *tile_value = static_cast<float>(0.5 * (p_lo + p_hi));
      if (tile_p_lo) {
        *tile_p_lo = p_lo;
        *tile_p_hi = p_hi;
      }
      return Decision::kTile;
    }
    return Decision::kSplit;
  }

  /// Early empty decision of a child cell from its parent's per-view bounds (eq. 24 bounded above):
  /// the parent's bounds contain the child's, so logit prior + Σ_{projected v} hi_v +
  /// Σ_{other v} parent_hi_v bounds the child's posterior from above, far tighter than the views'
  /// global bounds. Views are projected in decreasing order of the parent's bound width (the views
  /// whose footprint may narrow most), and the pass stops as soon as that bound is below
  /// logit(p_min_stored) (true: the cell is empty; the decision is the one the full sum gives,
  /// with twice the summation margin). Otherwise it returns false and marks the views it
  /// projected in known[] (their bounds in view_lo / view_hi), and Classify sums every view in view
  /// order as without this pass, so non-empty decisions and tile values are unchanged bit for bit.
  /// Only the posterior interval reported for an empty cell (leaf collapse) differs: it is
  /// [sigmoid(lower bound), sigmoid(upper bound)] of the same mixed parent / child sum, a valid
  /// interval.
  bool ParentBoundEmpty(const Box& box, const double* parent_lo, const double* parent_hi, double* view_lo,
                        double* view_hi, bool* known, double* tile_p_lo, double* tile_p_hi) const {
    const size_t n = views_.size();
    double bound_lo = logit_prior_, bound_hi = logit_prior_;
    uint16_t order[kMaxViewsForPruning];
    size_t m = 0;
    for (size_t v = 0; v < n; ++v) {
      known[v] = false;
      bound_lo += parent_lo[v];
      bound_hi += parent_hi[v];
      if (parent_lo[v] != parent_hi[v]) order[m++] = static_cast<uint16_t>(v);  // uniform: nothing to gain
    }
    SortByDecreasingWidth(parent_lo, parent_hi, order, m);  // the views whose footprint may narrow most first
    for (size_t a = 0; a < m; ++a) {
      const size_t v = order[a];
      double vlo, vhi;
      views_[v].CellBounds(box.lo, box.hi, &vlo, &vhi);
      vlo = std::max(vlo, parent_lo[v]);
      vhi = std::min(vhi, parent_hi[v]);
      view_lo[v] = vlo;
      view_hi[v] = vhi;
      known[v] = true;
      bound_lo += vlo - parent_lo[v];
      bound_hi += vhi - parent_hi[v];
      if (bound_hi + 2.0 * kBoundMargin < logit_min_stored_) {
        if (tile_p_lo) {
          *tile_p_lo = Sigmoid(bound_lo - 2.0 * kBoundMargin);
          *tile_p_hi = Sigmoid(bound_hi + 2.0 * kBoundMargin);
        }
        return true;
      }
    }
    return false;
  }

  /// Exact eq. (24) at every voxel centre of `box` (inside one leaf): acc[LeafOffset] = logit p.
  /// With per-view bounds of this box (from Classify), a view whose bounds coincide (lo == hi: a
  /// uniform footprint, or not seen at all) gives every voxel that same value and is added as a
  /// constant without projecting; only views whose footprint straddles an evidence change are
  /// projected per voxel, and a voxel whose partial sum plus the remaining views' upper bounds is
  /// already below logit(p_min_stored) is dropped (acc = -inf; it would not be stored anyway).
  /// Once every voxel of the block is dropped the remaining views are not projected (the result
  /// is the same). Without bounds (dense oracle) every view is projected at every voxel, in view
  /// order.
  void EvaluateExact(const Box& box, double* acc, const double* view_lo = nullptr,
                     const double* view_hi = nullptr) const {
    const size_t n = views_.size();
    double base = logit_prior_;
    const bool prune = view_lo != nullptr && n <= kMaxViewsForPruning;
    // The views projected per voxel: all of them without bounds, else the non-constant ones (a
    // constant view is added to `base`).
    uint32_t order_small[kMaxViewsForPruning];
    std::vector<uint32_t> order_large;
    uint32_t* order = order_small;
    if (n > kMaxViewsForPruning) {
      order_large.resize(n);
      order = order_large.data();
    }
    size_t m = 0;
    for (size_t v = 0; v < n; ++v) {
      if (view_lo && view_lo[v] == view_hi[v]) {
        base += view_lo[v];
        continue;
      }
      order[m++] = static_cast<uint32_t>(v);
    }
    // With bounds, views of wider bounds first (insertion sort, ties in view order: deterministic):
    // a view whose footprint straddles a large evidence change is the likeliest to push voxels below
    // logit(p_min_stored), so voxels are dropped, and whole blocks skipped, after fewer projections
    // (plaza-s1: 30 % of the per-view block projections skipped, against 21 % in view order).
    // Only the summation order of the log-odds changes.
    if (prune) SortByDecreasingWidth(view_lo, view_hi, order, m);
    // suffix_hi[q]: Σ of the upper bounds of the projected views order[q..m).
    double suffix_hi[kMaxViewsForPruning + 1];
    if (prune) {
      suffix_hi[m] = 0.0;
      for (size_t q = m; q-- > 0;) suffix_hi[q] = suffix_hi[q + 1] + view_hi[order[q]];
    }
    for (int i = box.lo.x(); i <= box.hi.x(); ++i)
      for (int j = box.lo.y(); j <= box.hi.y(); ++j)
        for (int k = box.lo.z(); k <= box.hi.z(); ++k) acc[LeafOffset(i, j, k)] = base;
    constexpr double kDropped = -std::numeric_limits<double>::infinity();
    // Largest log-odds of a voxel still alive (-inf: every voxel dropped).
    double alive_max = std::numeric_limits<double>::infinity();
    for (size_t q = 0; q < m; ++q) {
      // A voxel below this cannot reach p_min_stored any more (bounds of the remaining views).
      const double alive_min = prune ? logit_min_stored_ - kBoundMargin - suffix_hi[q] : kDropped;
      if (prune && alive_max < alive_min) {
        // No voxel of the block can reach p_min_stored: every one would be dropped at this view, and
        // the remaining views are not projected (the same result as projecting them).
        for (int i = box.lo.x(); i <= box.hi.x(); ++i)
          for (int j = box.lo.y(); j <= box.hi.y(); ++j)
            for (int k = box.lo.z(); k <= box.hi.z(); ++k) acc[LeafOffset(i, j, k)] = kDropped;
        return;
      }
      alive_max = kDropped;
      const ProjectedView& view = views_[order[q]];
      const Eigen::Vector3d& a2 = view.a2();
      if (!view.occluded()) {
        // Nearest pixels of the whole block first (branch-free, vectorized kernel, the same pixels
        // as EvidenceAt), then the look-ups; dropped voxels are skipped at the look-up.
        const float* evidence = view.evidence();
        const int ni = box.hi.x() - box.lo.x() + 1, nj = box.hi.y() - box.lo.y() + 1;
        const int k0 = box.lo.z(), nk = box.hi.z() - box.lo.z() + 1;
        int32_t pixel[512];
        volume_internal::NearestPixelBlock(view.kernel_camera(), view.a0().data(), view.a1().data(), a2.data(),
                                           view.t().data(), box.lo.x(), ni, box.lo.y(), nj, k0, nk, pixel);
        const int32_t* p = pixel;
        for (int i = box.lo.x(); i <= box.hi.x(); ++i) {
          for (int j = box.lo.y(); j <= box.hi.y(); ++j, p += nk) {
            double* row = acc + LeafOffset(i, j, 0);
            for (int t = 0; t < nk; ++t) {
              double& a = row[(k0 + t) & 7];
              if (prune && a < alive_min) {
                a = kDropped;
                continue;
              }
              a += p[t] >= 0 ? evidence[p[t]] : 0.0f;
              if (prune) alive_max = std::max(alive_max, a);
            }
          }
        }
        continue;
      }
      for (int i = box.lo.x(); i <= box.hi.x(); ++i) {
        for (int j = box.lo.y(); j <= box.hi.y(); ++j) {
          const Eigen::Vector3d rb = view.RowBase(i, j);
          double* row = acc + LeafOffset(i, j, 0);
          for (int k = box.lo.z(); k <= box.hi.z(); ++k) {
            double& a = row[k & 7];
            if (prune && a < alive_min) {
              a = kDropped;
              continue;
            }
            const double x = rb.x() + a2.x() * k, y = rb.y() + a2.y() * k, z = rb.z() + a2.z() * k;
            a += view.EvidenceAt(x, y, z);
            if (prune) alive_max = std::max(alive_max, a);
          }
        }
      }
    }
  }

  size_t view_count() const { return views_.size(); }

  double logit_prior() const { return logit_prior_; }

 private:
  const std::vector<ProjectedView>& views_;
  const HullOptions& options_;
  double logit_prior_, logit_min_stored_;
  std::vector<double> suffix_global_lo_, suffix_global_hi_;  // Σ_{u >= v} global bounds of view u
};

/// Stats of one task, summed at the end.
struct LevelCounts {
  explicit LevelCounts(size_t n) : count(n, 0) {}
  std::vector<long> count;  // indexed by level (log2 of the cell size); 0 = exact voxels
};

/// What a leaf-sized cell produced: a leaf (owned) or a tile over `tile_box`, or nothing.
struct LeafResult {
  std::unique_ptr<LeafT> leaf;
  bool tile = false;
  float tile_value = 0;
  Box tile_box;
};

class SparseBuilder {
 public:
  SparseBuilder(const HullEvaluator& eval, const Box& volume, const HullOptions& options, int top_level)
      : eval_(eval),
        volume_(volume),
        options_(options),
        top_level_(top_level),
        // 1e-9 below logit(p_min_stored): far above the rounding of Logit / Sigmoid, so a voxel below
        // it has Sigmoid < p_min_stored (the stored test itself stays Sigmoid(a) >= p_min_stored).
        store_below_logit_(Logit(options.p_min_stored) - 1e-9) {}

  /// Refines one leaf-aligned 8^3 cell (clipped to the volume), starting at cell size
  /// min(2^top_level, 8). parent_lo / parent_hi: per-view bounds of the enclosing coarser cell, or
  /// null.
  void RefineLeaf(const Eigen::Vector3i& origin, const double* parent_lo, const double* parent_hi, LeafResult* out,
                  LevelCounts* counts) const {
    const Box leaf_box = Intersect({origin, origin + Eigen::Vector3i::Constant(kLeafDim - 1)}, volume_);
    if (leaf_box.Empty()) return;
    const int start = std::min(top_level_, 3);
    const size_t n = eval_.view_count();
    double acc[512];
    // Per-view bounds of the cell being refined at each level (2 arrays of n per level <= 3), on
    // the stack for up to kStackViews views (no allocation per leaf cell).
    constexpr size_t kStackViews = 32;
    double bounds_small[8 * kStackViews];
    std::vector<double> bounds_large(n > kStackViews ? 8 * n : 0);
    double* bounds = n > kStackViews ? bounds_large.data() : bounds_small;
    auto lo_of = [&](int level) { return bounds + 2 * n * level; };
    auto hi_of = [&](int level) { return bounds + 2 * n * level + n; };
    auto leaf_of = [&]() -> LeafT* {
      if (!out->leaf) out->leaf = std::make_unique<LeafT>(openvdb::Coord(origin.x(), origin.y(), origin.z()), 0.0f, false);
      return out->leaf.get();
    };
    // Interval of the exact posteriors of every voxel of the leaf box, stored or not: exact values,
    // tile intervals, the bound intervals of empty cells, and for voxels dropped early by
    // EvaluateExact (p < p_min_stored) the lower bound of their cell.
    double leaf_p_lo = 1.0, leaf_p_hi = 0.0;
    auto widen = [&](double p_lo, double p_hi) {
      leaf_p_lo = std::min(leaf_p_lo, p_lo);
      leaf_p_hi = std::max(leaf_p_hi, p_hi);
    };
    auto store_exact = [&](const Box& b, const double* lo, const double* hi) {
      eval_.EvaluateExact(b, acc, lo, hi);
      counts->count[0] += b.Voxels();
      double dropped_p_lo = 0.0;  // lower bound of a dropped voxel's posterior (bounds of the cell)
      if (lo) {
        double l = eval_.logit_prior() - kBoundMargin;
        for (size_t v = 0; v < n; ++v) l += lo[v];
        dropped_p_lo = Sigmoid(l);
      }
      // The sigmoid is monotone, so the interval of the exact posteriors is that of the extreme
      // log-odds, and a voxel whose log-odds lie clearly below logit(p_min_stored) is not stored:
      // only the stored voxels (and the two extremes) pay for an exp.
      double acc_min = std::numeric_limits<double>::infinity(), acc_max = -acc_min;
      bool dropped = false;
      for (int i = b.lo.x(); i <= b.hi.x(); ++i)
        for (int j = b.lo.y(); j <= b.hi.y(); ++j)
          for (int k = b.lo.z(); k <= b.hi.z(); ++k) {
            const int off = LeafOffset(i, j, k);
            const double a = acc[off];
            if (a == -std::numeric_limits<double>::infinity()) {  // dropped: p < p_min_stored
              dropped = true;
              continue;
            }
            acc_min = std::min(acc_min, a);
            acc_max = std::max(acc_max, a);
            if (a < store_below_logit_) continue;  // Sigmoid(a) < p_min_stored
            const double p = Sigmoid(a);  // eq. (24): p = sigmoid(logit prior + Σ_i E_i)
            if (p >= options_.p_min_stored) leaf_of()->setValueOn(off, static_cast<float>(p));
          }
      if (dropped) widen(dropped_p_lo, options_.p_min_stored);
      if (acc_min <= acc_max) widen(Sigmoid(acc_min), Sigmoid(acc_max));
    };
    auto fill = [&](const Box& b, float value, double p_lo, double p_hi) {
      widen(p_lo, p_hi);
      LeafT* leaf = leaf_of();
      for (int i = b.lo.x(); i <= b.hi.x(); ++i)
        for (int j = b.lo.y(); j <= b.hi.y(); ++j)
          for (int k = b.lo.z(); k <= b.hi.z(); ++k) leaf->setValueOn(LeafOffset(i, j, k), value);
    };
    // Depth-first refinement inside the leaf; plo / phi are the enclosing cell's per-view bounds.
    // (A generic lambda that receives itself: recursion without std::function's indirection.)
    auto refine = [&](const auto& self, const Box& cell, int level, const double* plo, const double* phi) -> void {
      if ((1 << level) < kMinBoundedCell) {
        store_exact(cell, plo, phi);
        return;
      }
      ++counts->count[level];
      float value;
      double p_lo = 0, p_hi = 0;
      double* lo = lo_of(level);
      double* hi = hi_of(level);
      const Decision d = eval_.Classify(cell, plo, phi, lo, hi, &value, &p_lo, &p_hi);
      if (d == Decision::kEmpty) {
        widen(p_lo, p_hi);
        return;
      }
      if (d == Decision::kTile) {
        if (level == 3) {
          out->tile = true;
          out->tile_value = value;
          out->tile_box = cell;
        } else {
          fill(cell, value, p_lo, p_hi);
        }
        return;
      }
      if ((1 << level) == kMinBoundedCell) {
        store_exact(cell, lo, hi);
        return;
      }
      const int half = 1 << (level - 1);
      const Eigen::Vector3i base = AlignedOrigin(cell.lo, 1 << level);
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3i o = base + Eigen::Vector3i((c & 1) ? half : 0, (c & 2) ? half : 0, (c & 4) ? half : 0);
        const Box child = Intersect({o, o + Eigen::Vector3i::Constant(half - 1)}, cell);
        if (!child.Empty()) self(self, child, level - 1, lo, hi);
      }
    };
    const int size = 1 << start;
    for (int i = 0; i < kLeafDim; i += size)
      for (int j = 0; j < kLeafDim; j += size)
        for (int k = 0; k < kLeafDim; k += size) {
          const Eigen::Vector3i o = origin + Eigen::Vector3i(i, j, k);
          const Box cell = Intersect({o, o + Eigen::Vector3i::Constant(size - 1)}, leaf_box);
          if (!cell.Empty()) refine(refine, cell, start, parent_lo, parent_hi);
        }
    if (out->leaf && out->leaf->isEmpty()) out->leaf.reset();
    // Leaf collapse: a leaf whose voxels' exact posteriors (stored or not) all lie within
    // LeafTileErrorP() of their midpoint, on one side of 0.5, becomes a single tile. Its error is
    // no larger than the grid already allows (tiles, and p_min_stored below which voxels are 0).
    // The slack keeps the float-rounded tile within the bound.
    if (out->leaf && (leaf_p_lo >= 0.5 || leaf_p_hi < 0.5) &&
        leaf_p_hi - leaf_p_lo <= 2.0 * options_.LeafTileErrorP() - 1e-6) {
      out->leaf.reset();
      out->tile = true;
      out->tile_value = static_cast<float>(0.5 * (leaf_p_lo + leaf_p_hi));
      out->tile_box = leaf_box;
    }
  }

  static Eigen::Vector3i AlignedOrigin(const Eigen::Vector3i& p, int size) {
    return Eigen::Vector3i(FloorDiv(p.x(), size) * size, FloorDiv(p.y(), size) * size, FloorDiv(p.z(), size) * size);
  }

 private:
  const HullEvaluator& eval_;
  Box volume_;
  const HullOptions& options_;
  int top_level_;
  double store_below_logit_;
};

template <typename Fn>
void ForEachIndex(size_t n, bool threaded, size_t grain, const Fn& fn) {
  if (threaded) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, grain), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) fn(i);
    });
  } else {
    for (size_t i = 0; i < n; ++i) fn(i);
  }
}

std::vector<Eigen::Vector3i> AlignedCells(const Box& volume, int size) {
  std::vector<Eigen::Vector3i> cells;
  const Eigen::Vector3i a = SparseBuilder::AlignedOrigin(volume.lo, size);
  for (int i = a.x(); i <= volume.hi.x(); i += size)
    for (int j = a.y(); j <= volume.hi.y(); j += size)
      for (int k = a.z(); k <= volume.hi.z(); k += size) cells.emplace_back(i, j, k);
  return cells;
}

/// True iff every value of the CV_32FC1 map is finite: no value has the all-ones exponent of inf /
/// NaN (an integer max over the rows, which the compiler vectorizes; cv::checkRange was ~4 % of the
/// hull's CPU on plaza, serial).
bool AllFinite(const cv::Mat& map) {
  constexpr uint32_t kExponent = 0x7f800000u;
  uint32_t worst = 0;
  for (int y = 0; y < map.rows; ++y) {
    const float* row = map.ptr<float>(y);
    uint32_t w = 0;
    for (int x = 0; x < map.cols; ++x) {
      uint32_t bits;
      std::memcpy(&bits, row + x, sizeof(bits));
      w = std::max(w, bits & kExponent);
    }
    worst = std::max(worst, w);
  }
  return worst != kExponent;
}

void ValidateInputs(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
                    const VolumeSpec& volume, const HullOptions& options) {
  CheckOptions(options, "hull options");
  if (!(volume.voxel_size_m > 0) || !std::isfinite(volume.voxel_size_m))
    throw InputError("hull: volume voxel_size must be positive and finite, got " + std::to_string(volume.voxel_size_m));
  if (cameras.size() != evidence.size())
    throw InputError("hull: " + std::to_string(cameras.size()) + " cameras but " + std::to_string(evidence.size()) +
                     " evidence maps (expected one per camera)");
  for (size_t i = 0; i < cameras.size(); ++i) {
    const cv::Mat& e = evidence[i];
    const std::string who = "hull: evidence map of camera '" + cameras[i].name + "' (view " + std::to_string(i) + ")";
    if (e.type() != CV_32FC1) throw InputError(who + " must be CV_32FC1");
    if (e.cols != cameras[i].image_width || e.rows != cameras[i].image_height)
      throw InputError(who + " is " + std::to_string(e.cols) + "x" + std::to_string(e.rows) + ", expected the image size " +
                       std::to_string(cameras[i].image_width) + "x" + std::to_string(cameras[i].image_height));
    // NaN / inf: checked per view in parallel with its preparation (AllFinite, ComputeHull).
  }
}

}  // namespace

bool HullOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& what) {
    *error = what;
    return false;
  };
  if (!(coarsest_voxel_size_m > 0) || !std::isfinite(coarsest_voxel_size_m))
    return fail("coarsest_voxel_size_m must be positive, got " + std::to_string(coarsest_voxel_size_m));
  if (!(p_object_prior > 0 && p_object_prior < 1))
    return fail("p_object_prior must be in (0, 1), got " + std::to_string(p_object_prior));
  if (!std::isfinite(logit_offset)) return fail("logit_offset must be finite");
  if (min_views < 0) return fail("min_views must be >= 0, got " + std::to_string(min_views));
  if (!(p_min_stored > 0 && p_min_stored < 0.5))
    return fail("p_min_stored must be in (0, 0.5), got " + std::to_string(p_min_stored));
  if (!(p_uncertain_low >= 0 && p_uncertain_low <= 0.1))
    return fail("p_uncertain_low must be in [0, 0.1] (tile error <= p_uncertain_low / 2), got " + std::to_string(p_uncertain_low));
  if (!(p_uncertain_high >= 0.9 && p_uncertain_high <= 1))
    return fail("p_uncertain_high must be in [0.9, 1] (tile error <= (1 - p_uncertain_high) / 2), got " +
                std::to_string(p_uncertain_high));
  if (!(max_tile_error_p >= 0 && max_tile_error_p <= 0.05))
    return fail("max_tile_error_p must be in [0, 0.05], got " + std::to_string(max_tile_error_p));
  return true;
}

double HullOptions::LeafTileErrorP() const {
  return collapse_leaves ? std::max(max_tile_error_p, p_min_stored) : max_tile_error_p;
}

namespace {

std::shared_ptr<const openvdb::FloatTree> SeenMask(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
                                                   const VolumeSpec& volume, const HullOptions& options);

/// Keeps only the voxels seen by at least options.min_views views. The set of seen voxels is itself
/// a hull: with evidence K inside every image and prior logit -(min_views - 0.5) K, a voxel's
/// posterior is ~1 iff it is seen by >= min_views views, so the same coarse-to-fine machinery
/// builds it sparsely (only the frustum borders are refined).
/// The seen-voxel mask depends on the cameras, the volume and the options only, not on the
/// evidence: it is computed once per configuration and reused by later frames (a few
/// configurations are kept; the key holds every input bit for bit).
std::string SeenMaskKey(const std::vector<Camera>& cameras, const VolumeSpec& volume, const HullOptions& options) {
  std::string key;
  char buf[64];
  auto add = [&](double x) {
    std::snprintf(buf, sizeof(buf), "%a,", x);
    key += buf;
  };
  for (const Camera& c : cameras) {
    key += c.name + ':';
    add(c.image_width);
    add(c.image_height);
    for (int i = 0; i < 9; ++i) add(c.K(i / 3, i % 3));
    for (int i = 0; i < 9; ++i) add(c.cam_from_world_R(i / 3, i % 3));
    for (int i = 0; i < 3; ++i) add(c.cam_from_world_t(i));
    for (int i = 0; i < c.dist.size(); ++i) add(c.dist(i));
    key += ';';
  }
  for (int i = 0; i < 3; ++i) {
    add(volume.min_m(i));
    add(volume.max_m(i));
  }
  add(volume.voxel_size_m);
  add(options.min_views);
  add(options.coarsest_voxel_size_m);
  add(options.dense);
  add(options.collapse_leaves);
  add(options.max_tile_error_p);
  return key;
}

std::mutex g_seen_mutex;
std::map<std::string, std::shared_ptr<const openvdb::FloatTree>> g_seen_masks;
constexpr size_t kMaxSeenMasks = 4;

void RestrictToSeenVoxels(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
                          const VolumeSpec& volume, const HullOptions& options, openvdb::FloatTree* tree) {
  const std::string key = SeenMaskKey(cameras, volume, options);
  std::shared_ptr<const openvdb::FloatTree> mask_tree;
  {
    std::lock_guard<std::mutex> lock(g_seen_mutex);
    auto it = g_seen_masks.find(key);
    if (it != g_seen_masks.end()) mask_tree = it->second;
  }
  if (!mask_tree) {  // computed outside the lock (TBB tasks must not block on it); a race only repeats work
    mask_tree = SeenMask(cameras, evidence, volume, options);
    std::lock_guard<std::mutex> lock(g_seen_mutex);
    if (g_seen_masks.size() >= kMaxSeenMasks) g_seen_masks.clear();
    g_seen_masks.emplace(key, mask_tree);
  }
  tree->topologyIntersection(*mask_tree);
  // topologyIntersection deactivates values but keeps them: reset them to the background so that
  // value lookups (not only active-value iteration) see an empty voxel. Leaves through their value
  // masks (in parallel: the per-voxel iterator was most of this step), then the inactive tiles of
  // the internal nodes, which keep their values too, through the value iterator above leaf depth.
  openvdb::tree::LeafManager<openvdb::FloatTree> leaves(*tree);
  leaves.foreach(
      [](LeafT& leaf, size_t) {
        float* data = leaf.buffer().data();
        const LeafT::NodeMaskType& on = leaf.getValueMask();
        for (openvdb::Index i = 0; i < LeafT::SIZE; ++i)
          if (!on.isOn(i)) data[i] = 0.0f;
      },
      options.threaded);
  auto tile = tree->beginValueOff();
  tile.setMaxDepth(openvdb::FloatTree::ValueOffIter::LEAF_DEPTH - 1);
  for (; tile; ++tile)
    if (tile.getValue() != 0.0f) tile.setValue(0.0f);
  openvdb::tools::pruneInactive(*tree);
}

std::shared_ptr<const openvdb::FloatTree> SeenMask(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
                                                   const VolumeSpec& volume, const HullOptions& options) {
  constexpr float kSeenEvidence = 20.0f;
  std::vector<cv::Mat> seen;
  seen.reserve(evidence.size());
  for (const cv::Mat& e : evidence) seen.emplace_back(e.size(), CV_32FC1, cv::Scalar(kSeenEvidence));
  HullOptions mask_options = options;
  mask_options.min_views = 0;
  mask_options.logit_offset = -(options.min_views - 0.5) * kSeenEvidence;
  mask_options.p_object_prior = 0.5;
  mask_options.p_min_stored = 0.25;  // posteriors are ~0 or ~1: any threshold in between
  // Always the sparse path: the dense one stores every voxel active whatever its value, so its
  // mask would keep unseen voxels (and it costs a dense pass on a dense run's first frame). The
  // mask's posteriors are ~0 or ~1, far from the tile and storage thresholds, so the sparse mask is
  // the exact seen set (test VoxelsSeenByTooFewViewsAreEmptyAndTheRestUnchanged, dense and sparse).
  mask_options.dense = false;
  const HullResult mask = ComputeProbabilisticHull(cameras, seen, volume, mask_options);
  return std::make_shared<const openvdb::FloatTree>(mask.p_object->tree());
}

void ValidateOcclusion(const std::vector<Camera>& cameras, const std::vector<ViewOcclusion>& occlusion) {
  if (occlusion.empty()) return;
  if (occlusion.size() != cameras.size())
    throw InputError("hull: " + std::to_string(occlusion.size()) + " view occlusion entries for " +
                     std::to_string(cameras.size()) + " cameras (expected none or one per camera)");
  for (size_t i = 0; i < cameras.size(); ++i) {
    const ViewOcclusion& o = occlusion[i];
    if (o.Empty()) continue;
    const std::string who = "hull: occlusion of camera '" + cameras[i].name + "' (view " + std::to_string(i) + ")";
    const cv::Size size(cameras[i].image_width, cameras[i].image_height);
    if (o.front_depth_m.type() != CV_32FC1 || o.p_front.type() != CV_32FC1)
      throw InputError(who + ": front_depth_m and p_front must be CV_32FC1");
    if (o.front_depth_m.size() != size || o.p_front.size() != size)
      throw InputError(who + ": front_depth_m and p_front must have the image size " + std::to_string(size.width) +
                       "x" + std::to_string(size.height));
    double p_min, p_max;
    cv::minMaxLoc(o.p_front, &p_min, &p_max);
    if (!cv::checkRange(o.p_front) || p_min < 0.0 || p_max > 1.0)
      throw InputError(who + ": p_front must lie in [0, 1]");
    // +inf marks "no occluder"; NaN is an error (cv::checkRange rejects inf too, so compare).
    for (int y = 0; y < size.height; ++y) {
      const float* d = o.front_depth_m.ptr<float>(y);
      for (int x = 0; x < size.width; ++x)
        if (std::isnan(d[x])) throw InputError(who + ": front_depth_m contains NaN at pixel (" + std::to_string(x) + ", " +
                                               std::to_string(y) + ")");
    }
  }
}

HullResult ComputeHull(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
                       const VolumeSpec& volume, const HullOptions& options,
                       const std::vector<ViewOcclusion>& occlusion);

}  // namespace

HullResult ComputeProbabilisticHull(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
                                    const VolumeSpec& volume, const HullOptions& options,
                                    const std::vector<ViewOcclusion>& occlusion) {
  return ComputeHull(cameras, evidence, volume, options, occlusion);
}

HullResult ComputeProbabilisticHull(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
                                    const VolumeSpec& volume, const HullOptions& options) {
  return ComputeHull(cameras, evidence, volume, options, {});
}

namespace {

HullResult ComputeHull(const std::vector<Camera>& cameras, const std::vector<cv::Mat>& evidence,
                       const VolumeSpec& volume, const HullOptions& options,
                       const std::vector<ViewOcclusion>& occlusion) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  HullResult result;
  HullStats& s = result.stats;
  ValidateInputs(cameras, evidence, volume, options);
  ValidateOcclusion(cameras, occlusion);

  // Per-view preparation (min/max pyramids, validity radius, occluded evidence), one task per view.
  std::vector<std::unique_ptr<ProjectedView>> prepared(cameras.size());
  std::vector<uint8_t> finite(cameras.size(), 1);
  ForEachIndex(cameras.size(), options.threaded, 1, [&](size_t i) {
    finite[i] = AllFinite(evidence[i]) ? 1 : 0;
    prepared[i] = std::make_unique<ProjectedView>(cameras[i], evidence[i], volume.voxel_size_m,
                                                  occlusion.empty() ? nullptr : &occlusion[i]);
  });
  for (size_t i = 0; i < cameras.size(); ++i)
    if (!finite[i])
      throw InputError("hull: evidence map of camera '" + cameras[i].name + "' (view " + std::to_string(i) +
                       ") contains NaN or inf");
  std::vector<ProjectedView> views;
  views.reserve(cameras.size());
  for (auto& v : prepared) views.push_back(std::move(*v));
  prepared.clear();
  const HullEvaluator eval(views, options);
  s.prepare_s = since(t0);
  auto t_phase = Clock::now();

  // Levels: cell size 2^level voxels, level 0 = finest.
  const double ratio = std::max(1.0, options.coarsest_voxel_size_m / volume.voxel_size_m);
  const int top_level = options.dense ? 0 : std::clamp(static_cast<int>(std::lround(std::log2(ratio))), 0, 20);
  LevelCounts totals(static_cast<size_t>(top_level) + 1);

  const Box vol{volume.IndexMin(), volume.IndexMax()};
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("p_object_1");
  grid->setTransform(openvdb::math::Transform::createLinearTransform(volume.voxel_size_m));
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  openvdb::FloatTree& tree = grid->tree();

  std::vector<LeafResult> leaf_results;
  std::vector<std::pair<Box, float>> tiles;  // coarse tiles above leaf size
  std::vector<Eigen::Vector3i> leaf_cells;

  if (!vol.Empty() && options.dense) {
    // Oracle: every finest voxel, evaluated at its centre and stored (active) whatever its value.
    leaf_cells = AlignedCells(vol, kLeafDim);
    leaf_results.resize(leaf_cells.size());
    std::atomic<long> evaluated{0};
    ForEachIndex(leaf_cells.size(), options.threaded, 4, [&](size_t n) {
      const Box b = Intersect({leaf_cells[n], leaf_cells[n] + Eigen::Vector3i::Constant(kLeafDim - 1)}, vol);
      if (b.Empty()) return;
      double acc[512];
      eval.EvaluateExact(b, acc);
      auto leaf = std::make_unique<LeafT>(openvdb::Coord(leaf_cells[n].x(), leaf_cells[n].y(), leaf_cells[n].z()), 0.0f, false);
      for (int i = b.lo.x(); i <= b.hi.x(); ++i)
        for (int j = b.lo.y(); j <= b.hi.y(); ++j)
          for (int k = b.lo.z(); k <= b.hi.z(); ++k) {
            const int off = LeafOffset(i, j, k);
            leaf->setValueOn(off, static_cast<float>(Sigmoid(acc[off])));  // eq. (24)
          }
      evaluated += b.Voxels();
      leaf_results[n].leaf = std::move(leaf);
    });
    totals.count[0] = evaluated;
  } else if (!vol.Empty()) {
    const SparseBuilder builder(eval, vol, options, top_level);
    // Levels above leaf size, breadth first. Each cell keeps its per-view bounds (2 n doubles)
    // for its children.
    const size_t nv = views.size();
    std::vector<double> parent_bounds;   // bounds of the previous level's cells
    std::vector<int> parent_of;          // per cell: index into the previous level (-1: none)
    if (top_level > 3) {
      std::vector<Eigen::Vector3i> cells = AlignedCells(vol, 1 << top_level);
      parent_of.assign(cells.size(), -1);
      for (int level = top_level; level > 3; --level) {
        const int size = 1 << level;
        std::vector<Decision> decisions(cells.size());
        std::vector<float> values(cells.size());
        std::vector<double> cell_bounds(2 * nv * cells.size());
        ForEachIndex(cells.size(), options.threaded, 1, [&](size_t n) {
          const Box b = Intersect({cells[n], cells[n] + Eigen::Vector3i::Constant(size - 1)}, vol);
          const double* plo = parent_of[n] < 0 ? nullptr : &parent_bounds[2 * nv * parent_of[n]];
          decisions[n] = eval.Classify(b, plo, plo ? plo + nv : nullptr, &cell_bounds[2 * nv * n],
                                       &cell_bounds[2 * nv * n + nv], &values[n]);
        });
        totals.count[level] += static_cast<long>(cells.size());
        std::vector<Eigen::Vector3i> children;
        std::vector<int> children_parent;
        const int half = size / 2;
        for (size_t n = 0; n < cells.size(); ++n) {
          const Box b = Intersect({cells[n], cells[n] + Eigen::Vector3i::Constant(size - 1)}, vol);
          if (decisions[n] == Decision::kTile) tiles.emplace_back(b, values[n]);
          if (decisions[n] != Decision::kSplit) continue;
          for (int c = 0; c < 8; ++c) {
            const Eigen::Vector3i o = cells[n] + Eigen::Vector3i((c & 1) ? half : 0, (c & 2) ? half : 0, (c & 4) ? half : 0);
            if (Intersect({o, o + Eigen::Vector3i::Constant(half - 1)}, vol).Empty()) continue;
            children.push_back(o);
            children_parent.push_back(static_cast<int>(n));
          }
        }
        cells = std::move(children);
        parent_of = std::move(children_parent);
        parent_bounds = std::move(cell_bounds);
      }
      leaf_cells = std::move(cells);
    } else {
      leaf_cells = AlignedCells(vol, kLeafDim);
      parent_of.assign(leaf_cells.size(), -1);
    }
    s.coarse_s = since(t_phase);
    t_phase = Clock::now();
    // Leaf-sized cells, each refined independently (results by index: thread-count independent).
    leaf_results.resize(leaf_cells.size());
    const size_t n_levels = totals.count.size();
    std::vector<std::atomic<long>> counts(n_levels);
    for (auto& c : counts) c = 0;
    ForEachIndex(leaf_cells.size(), options.threaded, 8, [&](size_t n) {
      LevelCounts local(n_levels);
      const double* plo = parent_of[n] < 0 ? nullptr : &parent_bounds[2 * nv * parent_of[n]];
      builder.RefineLeaf(leaf_cells[n], plo, plo ? plo + nv : nullptr, &leaf_results[n], &local);
      for (size_t l = 0; l < n_levels; ++l)
        if (local.count[l]) counts[l] += local.count[l];
    });
    for (size_t l = 0; l < n_levels; ++l) totals.count[l] += counts[l];
    for (LeafResult& r : leaf_results)
      if (r.tile) tiles.emplace_back(r.tile_box, r.tile_value);
    s.leaves_s = since(t_phase);
  }

  if (options.dense) s.leaves_s = since(t_phase);
  t_phase = Clock::now();
  // Assembly (serial, fixed order).
  for (LeafResult& r : leaf_results)
    if (r.leaf) tree.addLeaf(r.leaf.release());
  for (const auto& [box, value] : tiles)
    tree.fill(openvdb::CoordBBox(openvdb::Coord(box.lo.x(), box.lo.y(), box.lo.z()),
                                 openvdb::Coord(box.hi.x(), box.hi.y(), box.hi.z())),
              value, true);

  s.assembly_s = since(t_phase);
  t_phase = Clock::now();
  if (options.min_views > 0 && !vol.Empty()) RestrictToSeenVoxels(cameras, evidence, volume, options, &tree);
  s.seen_s = since(t_phase);
  t_phase = Clock::now();

  result.p_object = grid;
  for (int level = top_level; level >= 0; --level) {
    s.voxels_evaluated_per_level.push_back(totals.count[level]);
    s.level_voxel_size_m.push_back(volume.voxel_size_m * (1 << level));
  }
  s.active_voxels = static_cast<long>(tree.activeVoxelCount());
  s.active_tiles = static_cast<long>(tree.activeTileCount());
  s.leaf_nodes = static_cast<long>(tree.leafCount());
  s.memory_bytes = static_cast<size_t>(tree.memUsage());
  s.stats_s = since(t_phase);
  s.seconds = since(t0);
  return result;
}

}  // namespace

}  // namespace obscura
