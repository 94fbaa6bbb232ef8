// The Hungarian method with potentials (Kuhn 1955), in its shortest
// augmenting path form: the one core behind SolveAssignment
// (linear_assignment.h) and the reduction of the JPDA weights
// (jpda_marginals.cc). Internal to uavtrack_assign; other code should call
// SolveAssignment, which accepts any shape and any pattern of forbidden pairs.
//
// Why it returns the dual potentials: the JPDA needs them, not the matching
// alone, to rescale every weight so that no product over- or underflows.
//
// Why doubles only: the JPDA's problem has integer costs (binary exponents of
// doubles, |cost| < 2200), and on integer costs this code is exact in double
// precision. Every value it forms (potentials, slacks, deltas) is a sum or a
// difference of costs and so an integer; in the phase that adds row i, the
// deltas are reduced costs (>= 0) that add up to the increase of the optimal
// cost of the first i rows, at most (2i - 1) C for |costs| <= C. So no
// potential exceeds r^2 C in magnitude nor any slack (2 r^2 + 1) C for r
// rows, and all stay exact while that is below 2^53. One version in doubles
// thus serves both callers, with +infinity as the forbidden entry (it stays
// +infinity through every subtraction of a finite delta, needing no test).
#ifndef UAVTRACK_ASSIGN_HUNGARIAN_H_
#define UAVTRACK_ASSIGN_HUNGARIAN_H_

#include <vector>

#include <Eigen/Core>

namespace uavtrack::assign {

// Row-major, so that the scan of one row's costs, the inner loop, reads
// contiguous memory.
using HungarianCosts = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Optimal primal and dual solution of min sum cost(i, col_of_row[i]) over the
// matchings that assign every row to a distinct column.
//   u_i + v_j <= cost(i, j) on every allowed entry, with equality on the
//   matching; v_j <= 0 on every column and v_j = 0 on unmatched columns.
struct HungarianSolution {
  std::vector<int> col_of_row;        // per row: its column (every row has one)
  std::vector<double> row_potential;  // u, per row
  std::vector<double> col_potential;  // v, per column
};

// Preconditions: rows <= cols; every entry finite or +infinity (forbidden);
// some matching assigns every row to an allowed column. Aborts when the last
// is violated (the search would never end). Any shape with rows <= cols,
// including 0 rows. O(rows^2 cols).
HungarianSolution SolveHungarian(const HungarianCosts& cost);

}  // namespace uavtrack::assign

#endif  // UAVTRACK_ASSIGN_HUNGARIAN_H_
