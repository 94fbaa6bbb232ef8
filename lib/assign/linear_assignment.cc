#include "lib/assign/linear_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "lib/assign/hungarian.h"

namespace uavtrack::assign {
namespace {

bool Allowed(double c) { return std::isfinite(c); }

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
  HungarianCosts shifted = transpose ? HungarianCosts(cost.transpose()) : HungarianCosts(cost);
  for (Eigen::Index k = 0; k < shifted.size(); ++k) {
    double& c = shifted.data()[k];
    c = Allowed(c) ? (c / 2 - lo / 2) * scale : big;
  }
  // No entry of `shifted` is forbidden, so every one of its rows is assigned.
  const std::vector<int> match = SolveHungarian(shifted).col_of_row;
  for (int r = 0; r < static_cast<int>(match.size()); ++r) {
    const int row = transpose ? match[r] : r;
    const int col = transpose ? r : match[r];
    if (!Allowed(cost(row, col))) continue;  // a `big` pair: not assigned
    result.col_of_row[row] = col;
    result.row_of_col[col] = row;
    ++result.pairs;
    result.cost += cost(row, col);
  }
  return result;
}

}  // namespace uavtrack::assign
