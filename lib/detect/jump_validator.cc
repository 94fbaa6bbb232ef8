#include "lib/detect/jump_validator.h"

#include <algorithm>

namespace uavtrack::detect {

bool PassesJump(const v1::JumpConfig& config, const CandidateHistory& history,
                int64_t t_ns, const Eigen::Vector3d& position_global) {
  if (!config.enabled() || history.empty()) return true;
  const ScanCandidates& previous = history.ago(0);
  if (previous.positions.empty()) return true;
  const double dt = static_cast<double>(t_ns - previous.t_ns) * 1e-9;
  const double bound = std::max(config.tau_min(), config.v_max() * dt);
  const double bound_sq = bound * bound;
  for (const Eigen::Vector3d& p : previous.positions) {
    if ((p - position_global).squaredNorm() <= bound_sq) return true;
  }
  return false;
}

}  // namespace uavtrack::detect
