// The worker pool the service processes scans on, and what it is for: a
// server with many open streams holds no thread per stream.
#include "server/worker_pool.h"

#include <dirent.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "gtest/gtest.h"
#include "lib/wire/scan_codec.h"
#include "tests/server/test_server.h"

namespace uavtrack::server {
namespace {

TEST(WorkerPoolTest, OneWorkerRunsTasksInTheOrderTheyWerePosted) {
  absl::Mutex mutex;
  std::vector<int> ran;
  {
    WorkerPool pool(1);
    for (int i = 0; i < 1000; ++i) {
      pool.Post([&, i] {
        absl::MutexLock lock(&mutex);
        ran.push_back(i);
      });
    }
  }  // the destructor runs what is still queued
  ASSERT_EQ(ran.size(), 1000u);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(ran[i], i);
}

TEST(WorkerPoolTest, RunsAsManyTasksAtOnceAsItHasWorkersAndQueuesTheRest) {
  absl::Mutex mutex;
  int running = 0;
  bool release = false;
  WorkerPool pool(3);
  EXPECT_EQ(pool.threads(), 3);
  // Three tasks that hold their workers until released: all three run at
  // once (else the wait below would not end).
  for (int i = 0; i < 3; ++i) {
    pool.Post([&] {
      absl::MutexLock lock(&mutex);
      ++running;
      mutex.Await(absl::Condition(&release));
    });
  }
  {
    absl::MutexLock lock(&mutex);
    ASSERT_TRUE(mutex.AwaitWithTimeout(absl::Condition(
                                           +[](int* n) { return *n == 3; }, &running),
                                       absl::Seconds(30)));  // a bound against hangs
  }
  // With every worker held, later tasks wait in the queue.
  int later_ran = 0;
  for (int i = 0; i < 5; ++i) {
    pool.Post([&] {
      absl::MutexLock lock(&mutex);
      ++later_ran;
    });
  }
  EXPECT_EQ(pool.queued(), 5u);
  {
    absl::MutexLock lock(&mutex);
    EXPECT_EQ(later_ran, 0);
    release = true;
    ASSERT_TRUE(mutex.AwaitWithTimeout(absl::Condition(
                                           +[](int* n) { return *n == 5; }, &later_ran),
                                       absl::Seconds(30)));
  }
  EXPECT_EQ(pool.queued(), 0u);
}

TEST(WorkerPoolTest, ZeroThreadsMeansOnePerHardwareThread) {
  EXPECT_EQ(WorkerThreadsFor(4), 4);
  EXPECT_GE(WorkerThreadsFor(0), 1);
  EXPECT_EQ(WorkerThreadsFor(0), std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
}

// A session's passes: one at a time, in order, whichever worker runs
// them, and the queue outlives its last owner while tasks remain.
TEST(SerialQueueTest, RunsItsTasksOneAtATimeInOrderOnAnyWorker) {
  absl::Mutex mutex;
  std::vector<int> ran;
  int overlaps = 0;
  std::atomic<int> running{0};
  {
    WorkerPool pool(4);
    auto queue = std::make_shared<SerialQueue>();
    for (int i = 0; i < 500; ++i) {
      queue->Post(pool, [&, i] {
        if (running.fetch_add(1) != 0) ++overlaps;
        {
          absl::MutexLock lock(&mutex);
          ran.push_back(i);
        }
        running.fetch_sub(1);
      });
    }
    queue.reset();  // the posted tasks keep it
  }                 // the pool runs everything queued before it stops
  EXPECT_EQ(overlaps, 0);
  ASSERT_EQ(ran.size(), 500u);
  for (int i = 0; i < 500; ++i) EXPECT_EQ(ran[i], i);
}

int ThreadsOfThisProcess() {
  DIR* tasks = opendir("/proc/self/task");
  if (tasks == nullptr) return -1;
  int n = 0;
  while (const dirent* entry = readdir(tasks)) n += entry->d_name[0] != '.';
  closedir(tasks);
  return n;
}

// With a thread per stream (gRPC's synchronous API), 80 open streams would
// add 80 threads; on the callback API with a pool of two workers, the
// streams hold none.
TEST(StreamThreadsTest, EightyOpenStreamsAddNoThreadEach) {
  ServerOptions options;
  options.worker_threads = 2;
  TestServer server(options);
  ASSERT_NE(server.server(), nullptr);
  EXPECT_EQ(server.server()->service().workers().threads(), 2);
  constexpr int kSessions = 40;
  std::vector<v1::CreateSessionResponse> sessions;
  for (int i = 0; i < kSessions; ++i) sessions.push_back(server.Create());
  // One stream of each kind first: gRPC's own threads are started by then.
  std::vector<std::unique_ptr<Publisher>> publishers;
  std::vector<std::unique_ptr<Subscriber>> subscribers;
  publishers.push_back(std::make_unique<Publisher>(server.stub(), sessions[0]));
  subscribers.push_back(std::make_unique<Subscriber>(server.stub(), sessions[0]));
  ASSERT_TRUE(server.WaitForLog("PublishScans stream opened", 1));
  ASSERT_TRUE(server.WaitForLog("SubscribeTracks stream opened", 1));
  const int before = ThreadsOfThisProcess();
  for (int i = 1; i < kSessions; ++i) {
    publishers.push_back(std::make_unique<Publisher>(server.stub(), sessions[i]));
    subscribers.push_back(std::make_unique<Subscriber>(server.stub(), sessions[i]));
  }
  ASSERT_TRUE(server.WaitForLog("PublishScans stream opened", kSessions));
  ASSERT_TRUE(server.WaitForLog("SubscribeTracks stream opened", kSessions));
  const int after = ThreadsOfThisProcess();
  EXPECT_LT(after - before, 10) << before << " threads before the 78 streams, " << after << " after";
  // Every stream still works: a scan published on each reaches its
  // session's subscriber.
  const std::vector<sim::SimFrame> scans = SimulatedScans(1);
  for (int i = 0; i < kSessions; ++i)
    ASSERT_TRUE(publishers[i]->Send(wire::EncodeScan(scans[0].scan, scans[0].sensor_pose)));
  for (int i = 0; i < kSessions; ++i) {
    EXPECT_TRUE(publishers[i]->Finish().ok());
    EXPECT_EQ(publishers[i]->response.scans_accepted(), 1);
  }
  for (auto& subscriber : subscribers) subscriber->Leave();
}

}  // namespace
}  // namespace uavtrack::server
