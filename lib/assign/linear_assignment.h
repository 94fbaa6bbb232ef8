// Optimal one-to-one assignment of rows to columns (the linear assignment
// problem), solved exactly by the Hungarian method with potentials
// (Kuhn 1955; O(n^2 m) for n <= m).
//
// Used wherever two sets are matched: detections to ground truth in the
// metrics, tracks to detections in the tracker. Pairs that must not be
// matched (outside a gate) carry +infinity. The solution has as many pairs as
// any assignment avoiding the forbidden ones can have and, among those, the
// least total cost; rows and columns left over stay unassigned.
#ifndef UAVTRACK_ASSIGN_LINEAR_ASSIGNMENT_H_
#define UAVTRACK_ASSIGN_LINEAR_ASSIGNMENT_H_

#include <vector>

#include <Eigen/Core>

namespace uavtrack::assign {

inline constexpr int kUnassigned = -1;

struct Assignment {
  std::vector<int> col_of_row;  // per row: its column or kUnassigned
  std::vector<int> row_of_col;  // per column: its row or kUnassigned
  int pairs = 0;
  double cost = 0.0;            // sum over the assigned pairs
};

// `cost` may be any shape, including empty; +infinity (or NaN) forbids a
// pair. Finite costs may be negative.
Assignment SolveAssignment(const Eigen::MatrixXd& cost);

}  // namespace uavtrack::assign

#endif  // UAVTRACK_ASSIGN_LINEAR_ASSIGNMENT_H_
