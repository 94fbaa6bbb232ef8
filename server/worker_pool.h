// A fixed set of threads that run posted tasks first come, first served.
// The service processes every scan on one: however many streams are open,
// the server runs as many detector and tracker passes at once as it has
// workers (ServerOptions::worker_threads), each to completion, instead of
// one thread per stream time-sliced by the kernel (bench/README.md, Load).
#ifndef UAVTRACK_SERVER_WORKER_POOL_H_
#define UAVTRACK_SERVER_WORKER_POOL_H_

#include <cstddef>
#include <deque>
#include <memory>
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

// Tasks of one owner (a session) run one at a time, in the order posted,
// on a WorkerPool's workers. Two streams feeding one session (two sensors)
// then never hold two workers with one waiting for the other's pass: the
// second scan waits in here, not on a worker. After each task the queue
// goes to the back of the pool's line, so a busy session does not hold a
// worker against the others. Post through a shared_ptr: a task may drop
// the last other reference to the queue's owner while it runs.
class SerialQueue : public std::enable_shared_from_this<SerialQueue> {
 public:
  void Post(WorkerPool& pool, WorkerPool::Task task) ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  void RunOne(WorkerPool& pool) ABSL_LOCKS_EXCLUDED(mutex_);

  absl::Mutex mutex_;
  std::deque<WorkerPool::Task> tasks_ ABSL_GUARDED_BY(mutex_);
  bool scheduled_ ABSL_GUARDED_BY(mutex_) = false;  // a RunOne is in the pool or running
};

// The workers a server gets for `requested` (ServerOptions::worker_threads):
// that many, or with 0 one per hardware thread (at least 1).
int WorkerThreadsFor(int requested);

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_WORKER_POOL_H_
