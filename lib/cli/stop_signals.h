// SIGINT and SIGTERM as a request to stop cleanly, for a program that has
// work to finish before it exits (frames to collect, files to write, a
// session to close): the program polls or waits on the request instead of
// being killed mid-way.
#ifndef UAVTRACK_CLI_STOP_SIGNALS_H_
#define UAVTRACK_CLI_STOP_SIGNALS_H_

#include <atomic>

#include "absl/synchronization/notification.h"

namespace uavtrack::cli {

class StopSignals {
 public:
  // Blocks SIGINT and SIGTERM in the calling thread, which every thread
  // started afterwards inherits, and takes them on a thread of its own with
  // sigwait (no handler: no thread is interrupted). Call it first in main,
  // before any thread starts (gRPC starts its own with the first channel).
  // The object lives until the process exits; later calls return it.
  static const StopSignals& Watch();

  // Notified at the first SIGINT or SIGTERM. A second one ends the process
  // at once with exit 128 + its number (as the shell reports a program a
  // signal killed): the way out for a user whose first one waits on a call
  // that hangs.
  const absl::Notification& requested() const { return requested_; }
  // SIGINT or SIGTERM once requested, 0 before.
  int signal() const { return signal_.load(); }

 private:
  StopSignals() = default;
  absl::Notification requested_;
  std::atomic<int> signal_{0};
};

}  // namespace uavtrack::cli

#endif  // UAVTRACK_CLI_STOP_SIGNALS_H_
