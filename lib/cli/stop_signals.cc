#include "lib/cli/stop_signals.h"

#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <thread>

namespace uavtrack::cli {

const StopSignals& StopSignals::Watch() {
  // Never destroyed: the waiting thread may still use it while the process
  // exits.
  static StopSignals* const watcher = [] {
    auto* created = new StopSignals();
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    std::thread([created, signals] {
      int signal = 0;
      while (sigwait(&signals, &signal) == 0) {
        int none = 0;
        if (!created->signal_.compare_exchange_strong(none, signal)) _exit(128 + signal);
        created->requested_.Notify();
      }
    }).detach();
    return created;
  }();
  return *watcher;
}

}  // namespace uavtrack::cli
