// The candidates of the last few scans, in the global frame, that Layers 2
// and 3 look back on. A candidate is a cluster that passed Layer 1; it enters
// the history whether or not Layers 2 and 3 accept it, so that a new target
// can earn its acceptance over the next scans instead of being locked out by
// the targets already accepted.
#ifndef UAVTRACK_DETECT_CANDIDATE_HISTORY_H_
#define UAVTRACK_DETECT_CANDIDATE_HISTORY_H_

#include <cstdint>
#include <deque>
#include <vector>

#include <Eigen/Core>

namespace uavtrack::detect {

struct ScanCandidates {
  int64_t t_ns = 0;
  std::vector<Eigen::Vector3d> positions;  // global frame G
};

// Holds the most recent `capacity` scans, every scan (an empty one too, so
// that "the previous scan" means the previous scan).
class CandidateHistory {
 public:
  explicit CandidateHistory(int capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  void Push(ScanCandidates scan) {
    scans_.push_front(std::move(scan));
    if (static_cast<int>(scans_.size()) > capacity_) scans_.pop_back();
  }
  int size() const { return static_cast<int>(scans_.size()); }
  bool empty() const { return scans_.empty(); }
  // i = 0 is the most recent scan.
  const ScanCandidates& ago(int i) const { return scans_[i]; }

 private:
  int capacity_;
  std::deque<ScanCandidates> scans_;
};

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_CANDIDATE_HISTORY_H_
