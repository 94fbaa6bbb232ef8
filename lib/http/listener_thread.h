// The accept loop of a bound cpp-httplib server on a thread of its own,
// and its stop: what both HTTP listeners (the ground station's web map,
// the server's /metrics) need.
#ifndef UAVTRACK_HTTP_LISTENER_THREAD_H_
#define UAVTRACK_HTTP_LISTENER_THREAD_H_

#include <httplib.h>

#include <thread>

#include "absl/synchronization/notification.h"
#include "absl/time/time.h"

namespace uavtrack::http {

class ListenerThread {
 public:
  ListenerThread() = default;
  ListenerThread(const ListenerThread&) = delete;
  ListenerThread& operator=(const ListenerThread&) = delete;
  ~ListenerThread() { Stop(); }

  // Runs server.listen_after_bind() on a new thread. `server` is bound
  // already and outlives Stop (declare this member after it).
  void Start(httplib::Server& server) {
    server_ = &server;
    thread_ = std::thread([this] {
      server_->listen_after_bind();
      done_.Notify();
    });
  }

  // Stops the server and joins the thread; nothing if not started or
  // stopped already.
  void Stop() {
    if (!thread_.joinable()) return;
    // stop() closes the listening socket only once listen_after_bind()
    // runs: until the thread says it returned, ask again.
    do {
      server_->stop();
    } while (!done_.WaitForNotificationWithTimeout(absl::Milliseconds(20)));
    thread_.join();
  }

 private:
  httplib::Server* server_ = nullptr;
  std::thread thread_;
  absl::Notification done_;
};

}  // namespace uavtrack::http

#endif  // UAVTRACK_HTTP_LISTENER_THREAD_H_
