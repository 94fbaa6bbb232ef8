// The ground station: follows sessions of uavtrack_server (one thread per
// ticket, lib/client/session_follower.h has the protocol), keeps what it
// knows of them on a TrackBoard, and hands every frame, the sessions'
// counters and a clock tick to its outputs (frame_sink.h). The program
// (client/uavtrack_ground_station.cc) chooses the outputs from its flags.
#ifndef UAVTRACK_CLIENT_STATION_GROUND_STATION_H_
#define UAVTRACK_CLIENT_STATION_GROUND_STATION_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/synchronization/notification.h"
#include "absl/time/time.h"
#include "client/station/frame_sink.h"
#include "client/track_board.h"
#include "lib/client/session_follower.h"

namespace uavtrack::client {

struct StationOptions {
  FollowOptions follow;
  // How often each followed session's counters are asked for (GetStats).
  absl::Duration stats_period = absl::Seconds(1);
  // Whether an output draws the whole history (the SVG map): the board
  // keeps every track row only then (TrackBoard::rows).
  bool keep_rows = true;
};

class GroundStation {
 public:
  GroundStation(std::vector<std::unique_ptr<FrameSink>> outputs, StationOptions options);

  // Follows the session of one ticket file until it ends or Stop(); the
  // follower's error when it gives up (a ticket refused at the start).
  absl::Status Follow(const std::string& ticket_path);

  // Hands the outputs a clock tick (call about twice a second).
  void Tick(absl::Time now);
  // Asks every output to write now what it keeps for later (SIGUSR1).
  void Flush();
  // Ends every Follow at once, from any thread.
  void Stop();
  // Closes every output; the first error.
  absl::Status Close();

  // A line on stdout, for scripts that wait for it ("subscribed to ...").
  // An output drawing on the terminal (the table) shows it instead.
  void Announce(const std::string& line);
  // A line for the user on stderr, or in the table while it is drawn on
  // the terminal stderr goes to.
  void Say(const std::string& line);

 private:
  // Reads the frames of one subscription until it ends.
  grpc::Status Subscribe(SessionFollower& follower, grpc::ClientContext& context);
  // Asks for the session's counters every stats_period until `done`.
  void PollStats(std::shared_ptr<grpc::Channel> channel, SessionTicket ticket, const absl::Notification& done);
  void Take(const std::string& session, const v1::TrackFrame& frame);
  // Says an output's error once per distinct message.
  void Report(const absl::Status& status) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  // Hands `line` to the outputs (FrameSink::Shows), then writes it to
  // stdout (`announce`) or stderr unless one of them took it.
  void Tell(const std::string& line, bool announce) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  void Register(SessionFollower* follower);
  void Unregister(SessionFollower* follower);
  bool Track(grpc::ClientContext* context);
  void Untrack(grpc::ClientContext* context);

  const StationOptions options_;
  absl::Mutex mutex_;  // the board, the outputs, stdout and stderr, and what
                       // Stop() reaches
  std::vector<std::unique_ptr<FrameSink>> outputs_ ABSL_GUARDED_BY(mutex_);
  TrackBoard board_ ABSL_GUARDED_BY(mutex_);
  bool stopping_ ABSL_GUARDED_BY(mutex_) = false;
  std::set<grpc::ClientContext*> contexts_ ABSL_GUARDED_BY(mutex_);
  std::set<SessionFollower*> followers_ ABSL_GUARDED_BY(mutex_);
  std::set<std::string> said_ ABSL_GUARDED_BY(mutex_);  // output errors already reported
};

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_GROUND_STATION_H_
