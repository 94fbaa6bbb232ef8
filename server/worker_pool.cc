#include "server/worker_pool.h"

#include <algorithm>
#include <utility>

namespace uavtrack::server {

WorkerPool::WorkerPool(int threads) {
  threads_.reserve(std::max(threads, 1));
  for (int i = 0; i < std::max(threads, 1); ++i) threads_.emplace_back([this] { Work(); });
}

WorkerPool::~WorkerPool() {
  {
    absl::MutexLock lock(&mutex_);
    stopping_ = true;
  }
  for (std::thread& thread : threads_) thread.join();
}

void WorkerPool::Post(Task task) {
  absl::MutexLock lock(&mutex_);
  queue_.push_back(std::move(task));
}

size_t WorkerPool::queued() const {
  absl::MutexLock lock(&mutex_);
  return queue_.size();
}

void WorkerPool::Work() {
  while (true) {
    Task task;
    {
      // Post and the destructor change what HasWorkLocked reads under
      // mutex_: the Mutex re-evaluates it when they release it.
      absl::MutexLock lock(&mutex_, absl::Condition(this, &WorkerPool::HasWorkLocked));
      if (queue_.empty()) return;  // stopping, and nothing left to run
      task = std::move(queue_.front());
      queue_.pop_front();
    }
    std::move(task)();
  }
}

void SerialQueue::Post(WorkerPool& pool, WorkerPool::Task task) {
  {
    absl::MutexLock lock(&mutex_);
    tasks_.push_back(std::move(task));
    if (scheduled_) return;
    scheduled_ = true;
  }
  pool.Post([self = shared_from_this(), &pool] { self->RunOne(pool); });
}

void SerialQueue::RunOne(WorkerPool& pool) {
  WorkerPool::Task task;
  {
    absl::MutexLock lock(&mutex_);
    task = std::move(tasks_.front());
    tasks_.pop_front();
  }
  std::move(task)();
  {
    absl::MutexLock lock(&mutex_);
    if (tasks_.empty()) {
      scheduled_ = false;
      return;
    }
  }
  pool.Post([self = shared_from_this(), &pool] { self->RunOne(pool); });
}

int WorkerThreadsFor(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace uavtrack::server
