#include "lib/detect/consistency_validator.h"

#include <algorithm>

namespace uavtrack::detect {

int CountConsistentScans(const v1::ConsistencyConfig& config,
                         const CandidateHistory& history, int64_t t_ns,
                         const Eigen::Vector3d& position_global) {
  const double d_sq = config.d_cons() * config.d_cons();
  const int scans = std::min(config.k(), history.size());
  int votes = 0;
  for (int i = 0; i < scans; ++i) {
    const ScanCandidates& past = history.ago(i);
    if (static_cast<double>(t_ns - past.t_ns) * 1e-9 >= config.t_cons()) break;
    for (const Eigen::Vector3d& p : past.positions) {
      if ((p - position_global).squaredNorm() < d_sq) {
        ++votes;
        break;
      }
    }
  }
  return votes;
}

bool PassesConsistency(const v1::ConsistencyConfig& config,
                       const CandidateHistory& history, int64_t t_ns,
                       const Eigen::Vector3d& position_global) {
  if (!config.enabled()) return true;
  return CountConsistentScans(config, history, t_ns, position_global) >= config.m();
}

}  // namespace uavtrack::detect
