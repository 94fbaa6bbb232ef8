#include "lib/assign/hungarian.h"

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <utility>

namespace uavtrack::assign {

HungarianSolution SolveHungarian(const HungarianCosts& cost) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based potentials; column 0 is the virtual start of each search.
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0), min_slack(m + 1);
  std::vector<int> row_at(m + 1, 0), way(m + 1, 0);
  std::vector<char> used(m + 1);
  for (int i = 1; i <= n; ++i) {
    row_at[0] = i;
    int j0 = 0;
    min_slack.assign(m + 1, inf);
    used.assign(m + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = row_at[j0];
      const double* row_cost = cost.data() + static_cast<Eigen::Index>(i0 - 1) * m;  // row i0 (row-major)
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double slack = row_cost[j - 1] - u[i0] - v[j];  // +inf when forbidden
        if (slack < min_slack[j]) {
          min_slack[j] = slack;
          way[j] = j0;
        }
        if (min_slack[j] < delta) {
          delta = min_slack[j];
          j1 = j;
        }
      }
      if (j1 == 0) {  // no allowed column left to reach: row i cannot be assigned
        std::fprintf(stderr, "SolveHungarian: row %d of a %d x %d matrix cannot be assigned\n", i - 1, n, m);
        std::abort();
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
  HungarianSolution solution;
  solution.col_of_row.assign(n, -1);
  for (int j = 1; j <= m; ++j) {
    if (row_at[j] != 0) solution.col_of_row[row_at[j] - 1] = j - 1;
  }
  u.erase(u.begin());  // drop the 1-based padding, without a new allocation
  v.erase(v.begin());
  solution.row_potential = std::move(u);
  solution.col_potential = std::move(v);
  return solution;
}

}  // namespace uavtrack::assign
