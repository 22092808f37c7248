// SPDX-License-Identifier: Apache-2.0
/// @file label_matching.cc
/// @brief Hungarian assignment (potentials form, O(n^2 m)) and id-switch counting.
#include "obscura/eval/label_matching.h"

#include <limits>
#include <map>
#include <stdexcept>

namespace obscura::eval {
namespace {

/// Minimum-cost assignment of every row of `cost` (n rows <= m columns) to a distinct column.
/// Classic shortest-augmenting-path Hungarian algorithm with row/column potentials; returns the
/// column of each row. Costs are int64 (negated overlaps), so the optimum is exact.
std::vector<int> HungarianMinCost(const std::vector<std::vector<std::int64_t>>& cost) {
  const int n = static_cast<int>(cost.size());
  const int m = n > 0 ? static_cast<int>(cost[0].size()) : 0;
  constexpr std::int64_t kInf = std::numeric_limits<std::int64_t>::max() / 4;
  // 1-based arrays; column 0 is the virtual start of each augmenting path.
  std::vector<std::int64_t> u(n + 1, 0), v(m + 1, 0);
  std::vector<int> row_of_col(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    row_of_col[0] = i;
    int j0 = 0;
    std::vector<std::int64_t> min_v(m + 1, kInf);
    std::vector<bool> used(m + 1, false);
    do {
      used[j0] = true;
      const int i0 = row_of_col[j0];
      std::int64_t delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const std::int64_t reduced = cost[i0 - 1][j - 1] - u[i0] - v[j];
        if (reduced < min_v[j]) {
          min_v[j] = reduced;
          way[j] = j0;
        }
        if (min_v[j] < delta) {
          delta = min_v[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of_col[j]] += delta;
          v[j] -= delta;
        } else {
          min_v[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of_col[j0] != 0);
    do {
      const int j1 = way[j0];
      row_of_col[j0] = row_of_col[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of_row(n, -1);
  for (int j = 1; j <= m; ++j)
    if (row_of_col[j] != 0) col_of_row[row_of_col[j] - 1] = j - 1;
  return col_of_row;
}

}  // namespace

LabelAssignment MaxOverlapAssignment(const std::vector<std::vector<std::int64_t>>& overlap) {
  const int rows = static_cast<int>(overlap.size());
  const int cols = rows > 0 ? static_cast<int>(overlap[0].size()) : 0;
  for (const auto& row : overlap) {
    if (static_cast<int>(row.size()) != cols)
      throw std::invalid_argument("MaxOverlapAssignment: rows of different lengths");
    for (std::int64_t o : row)
      if (o < 0) throw std::invalid_argument("MaxOverlapAssignment: negative overlap");
  }
  LabelAssignment result;
  result.column_of_row.assign(rows, -1);
  result.row_of_column.assign(cols, -1);
  if (rows == 0 || cols == 0) return result;

  // The algorithm wants rows <= columns: transpose otherwise. Maximising overlap = minimising
  // its negation; every row gets some column, zero-overlap pairs are dropped afterwards.
  const bool transpose = rows > cols;
  const int n = transpose ? cols : rows, m = transpose ? rows : cols;
  std::vector<std::vector<std::int64_t>> cost(n, std::vector<std::int64_t>(m));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) cost[i][j] = -(transpose ? overlap[j][i] : overlap[i][j]);
  const std::vector<int> match = HungarianMinCost(cost);
  for (int i = 0; i < n; ++i) {
    if (match[i] < 0) continue;
    const int r = transpose ? match[i] : i;
    const int c = transpose ? i : match[i];
    if (overlap[r][c] <= 0) continue;
    result.column_of_row[r] = c;
    result.row_of_column[c] = r;
    result.total_overlap += overlap[r][c];
  }
  return result;
}

IdSwitchCount CountIdSwitches(const std::vector<std::vector<LabelPair>>& matches_per_frame) {
  IdSwitchCount count;
  count.per_frame.assign(matches_per_frame.size(), 0);
  std::map<int, int> last_truth_of_predicted, last_predicted_of_truth;
  for (size_t f = 0; f < matches_per_frame.size(); ++f) {
    for (const LabelPair& pair : matches_per_frame[f]) {
      const auto p = last_truth_of_predicted.find(pair.predicted);
      const auto t = last_predicted_of_truth.find(pair.truth);
      const bool predicted_changed = p != last_truth_of_predicted.end() && p->second != pair.truth;
      const bool truth_changed = t != last_predicted_of_truth.end() && t->second != pair.predicted;
      if (predicted_changed || truth_changed) ++count.per_frame[f];
    }
    // Update after the whole frame so that the order of pairs within a frame does not matter.
    for (const LabelPair& pair : matches_per_frame[f]) {
      last_truth_of_predicted[pair.predicted] = pair.truth;
      last_predicted_of_truth[pair.truth] = pair.predicted;
    }
    count.total += count.per_frame[f];
  }
  return count;
}

}  // namespace obscura::eval
