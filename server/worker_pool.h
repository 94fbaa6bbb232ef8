// A fixed set of threads that run posted tasks first come, first served.
// The service processes every scan on one: however many streams are open,
// the server runs as many detector and tracker passes at once as it has
// workers (ServerOptions::worker_threads), each to completion, instead of
// one thread per stream time-sliced by the kernel (bench/README.md, Load).
#ifndef UAVTRACK_SERVER_WORKER_POOL_H_
#define UAVTRACK_SERVER_WORKER_POOL_H_

#include <cstddef>
#include <deque>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/functional/any_invocable.h"
#include "absl/synchronization/mutex.h"

namespace uavtrack::server {

class WorkerPool {
 public:
  using Task = absl::AnyInvocable<void() &&>;

  // `threads` >= 1 workers, started now.
  explicit WorkerPool(int threads);
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  // Runs every task still queued, then joins the workers.
  ~WorkerPool();

  // Queues `task` behind those posted before it; never blocks on a task.
  void Post(Task task) ABSL_LOCKS_EXCLUDED(mutex_);

  int threads() const { return static_cast<int>(threads_.size()); }
  // Tasks posted and not yet started.
  size_t queued() const ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  void Work() ABSL_LOCKS_EXCLUDED(mutex_);
  // What an idle worker waits for (absl::Condition).
  bool HasWorkLocked() const ABSL_SHARED_LOCKS_REQUIRED(mutex_) { return !queue_.empty() || stopping_; }

  mutable absl::Mutex mutex_;
  std::deque<Task> queue_ ABSL_GUARDED_BY(mutex_);
  bool stopping_ ABSL_GUARDED_BY(mutex_) = false;
  std::vector<std::thread> threads_;
};

// The workers a server gets for `requested` (ServerOptions::worker_threads):
// that many, or with 0 one per hardware thread (at least 1).
int WorkerThreadsFor(int requested);

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_WORKER_POOL_H_
