#include "lib/assign/linear_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavtrack::assign {
namespace {

bool Allowed(double c) { return std::isfinite(c); }

// Hungarian method for rows <= cols on a matrix without forbidden entries:
// every row is assigned. Returns the column of each row.
std::vector<int> SolveDense(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based potentials; column 0 is the virtual start of each search.
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> row_at(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    row_at[0] = i;
    int j0 = 0;
    std::vector<double> min_slack(m + 1, inf);
    std::vector<char> used(m + 1, false);
    do {
      used[j0] = true;
      const int i0 = row_at[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double slack = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (slack < min_slack[j]) {
          min_slack[j] = slack;
          way[j] = j0;
        }
        if (min_slack[j] < delta) {
          delta = min_slack[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_at[j]] += delta;
          v[j] -= delta;
        } else {
          min_slack[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_at[j0] != 0);
    do {  // augment along the alternating path back to the start
      const int j1 = way[j0];
      row_at[j0] = row_at[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of_row(n, kUnassigned);
  for (int j = 1; j <= m; ++j) {
    if (row_at[j] != 0) col_of_row[row_at[j] - 1] = j - 1;
  }
  return col_of_row;
}

}  // namespace

Assignment SolveAssignment(const Eigen::MatrixXd& cost) {
  Assignment result;
  result.col_of_row.assign(cost.rows(), kUnassigned);
  result.row_of_col.assign(cost.cols(), kUnassigned);
  if (cost.size() == 0) return result;

  // Finite costs are mapped onto [0, 1] (halved first, so that even costs
  // near +-DBL_MAX have a finite span) and forbidden pairs become one cost
  // `big` > min(rows, cols): then any k+1 allowed pairs cost less than k
  // allowed pairs plus one forbidden one, and the optimum first maximises
  // the number of allowed pairs, then minimises their cost.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Eigen::Index k = 0; k < cost.size(); ++k) {
    const double c = cost.data()[k];
    if (!Allowed(c)) continue;
    lo = std::min(lo, c);
    hi = std::max(hi, c);
  }
  if (!(lo <= hi)) return result;  // everything forbidden
  const double half_span = hi / 2 - lo / 2;
  const double scale = half_span > 0 ? 1.0 / half_span : 1.0;
  const double big = static_cast<double>(std::min(cost.rows(), cost.cols())) + 1.0;
  const bool transpose = cost.rows() > cost.cols();
  Eigen::MatrixXd shifted = transpose ? Eigen::MatrixXd(cost.transpose()) : cost;
  for (Eigen::Index k = 0; k < shifted.size(); ++k) {
    double& c = shifted.data()[k];
    c = Allowed(c) ? (c / 2 - lo / 2) * scale : big;
  }
  const std::vector<int> match = SolveDense(shifted);
  for (int r = 0; r < static_cast<int>(match.size()); ++r) {
    const int row = transpose ? match[r] : r;
    const int col = transpose ? r : match[r];
    if (match[r] == kUnassigned || !Allowed(cost(row, col))) continue;
    result.col_of_row[row] = col;
    result.row_of_col[col] = row;
    ++result.pairs;
    result.cost += cost(row, col);
  }
  return result;
}

}  // namespace uavtrack::assign
