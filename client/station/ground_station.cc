#include "client/station/ground_station.h"

#include <cstdio>
#include <thread>
#include <utility>

#include "client/connection_flags.h"
#include "lib/wire/service_metadata.h"

namespace uavtrack::client {

GroundStation::GroundStation(std::vector<std::unique_ptr<FrameSink>> outputs, StationOptions options)
    : options_(std::move(options)), outputs_(std::move(outputs)), board_(options_.keep_rows) {}

absl::Status GroundStation::Follow(const std::string& ticket_path) {
  SessionFollower follower(
      ticket_path, [](const SessionTicket& ticket) { return ConnectionFromFlags(&ticket); },
      [this](const std::string& line) { Say(line); }, options_.follow);
  if (absl::Status opened = follower.Open(); !opened.ok()) return opened;
  Register(&follower);
  absl::Status result = absl::OkStatus();
  FollowEnd why = FollowEnd::kStopped;
  while (true) {
    grpc::ClientContext context;
    Authorize(context, follower.ticket());
    if (!Track(&context)) break;  // stopping
    const grpc::Status status = Subscribe(follower, context);
    Untrack(&context);
    const SessionFollower::Decision next = follower.After(status, context);
    if (next.next == SessionFollower::Next::kRetry) continue;
    if (next.next == SessionFollower::Next::kFail) {
      result = next.error;
      why = FollowEnd::kFailed;
    } else if (!follower.stopped()) {
      why = FollowEnd::kEnded;
    }
    break;
  }
  Unregister(&follower);
  absl::MutexLock lock(&mutex_);
  for (const std::unique_ptr<FrameSink>& output : outputs_) {
    Report(output->Ended(follower.ticket().session_id, why, board_));
  }
  return result;
}

grpc::Status GroundStation::Subscribe(SessionFollower& follower, grpc::ClientContext& context) {
  const SessionTicket ticket = follower.ticket();
  v1::SessionRef ref;
  ref.set_session_id(ticket.session_id);
  std::unique_ptr<grpc::ClientReader<v1::TrackFrame>> reader = follower.stub().SubscribeTracks(&context, ref);
  reader->WaitForInitialMetadata();
  absl::Notification done;
  std::thread stats;
  if (context.GetServerInitialMetadata().count(wire::kSubscribedKey) > 0) {
    follower.Reached();
    Announce("subscribed to session " + ticket.session_id);
    stats = std::thread([&] { PollStats(follower.channel(), ticket, done); });
  }
  v1::TrackFrame frame;
  while (reader->Read(&frame)) Take(ticket.session_id, frame);
  const grpc::Status status = reader->Finish();
  done.Notify();
  if (stats.joinable()) stats.join();
  return status;
}

void GroundStation::PollStats(std::shared_ptr<grpc::Channel> channel, SessionTicket ticket,
                              const absl::Notification& done) {
  std::unique_ptr<v1::PerceptionService::Stub> stub = v1::PerceptionService::NewStub(channel);
  v1::SessionRef ref;
  ref.set_session_id(ticket.session_id);
  // A periodic poll, not a synchronisation: the wait ends early when the
  // subscription does.
  while (!done.WaitForNotificationWithTimeout(options_.stats_period)) {
    grpc::ClientContext context;
    Authorize(context, ticket);
    context.set_deadline(std::chrono::system_clock::now() + absl::ToChronoMilliseconds(options_.stats_period));
    v1::SessionStatsMessage stats;
    if (!stub->GetStats(&context, ref, &stats).ok()) continue;  // the subscription will say why
    absl::MutexLock lock(&mutex_);
    for (const std::unique_ptr<FrameSink>& output : outputs_) Report(output->Stats(ticket.session_id, stats));
  }
}

void GroundStation::Take(const std::string& session, const v1::TrackFrame& frame) {
  absl::MutexLock lock(&mutex_);
  for (const std::unique_ptr<FrameSink>& output : outputs_) Report(output->Received(session, frame));
  if (!board_.Update(session, frame)) return;
  for (const std::unique_ptr<FrameSink>& output : outputs_) Report(output->Took(session, frame, board_));
}

void GroundStation::Tick(absl::Time now) {
  absl::MutexLock lock(&mutex_);
  for (const std::unique_ptr<FrameSink>& output : outputs_) Report(output->Tick(board_, now));
}

void GroundStation::Flush() {
  absl::MutexLock lock(&mutex_);
  for (const std::unique_ptr<FrameSink>& output : outputs_) Report(output->Flush(board_));
}

absl::Status GroundStation::Close() {
  absl::MutexLock lock(&mutex_);
  absl::Status first;
  for (const std::unique_ptr<FrameSink>& output : outputs_) first.Update(output->Close(board_));
  return first;
}

void GroundStation::Report(const absl::Status& status) {
  if (status.ok() || !said_.insert(std::string(status.message())).second) return;
  Tell("error: " + std::string(status.message()), /*announce=*/false);
}

void GroundStation::Tell(const std::string& line, bool announce) {
  bool shown = false;
  for (const std::unique_ptr<FrameSink>& output : outputs_) shown |= output->Shows(line, announce, board_);
  if (shown) return;
  std::FILE* const stream = announce ? stdout : stderr;
  std::fprintf(stream, "%s\n", line.c_str());
  std::fflush(stream);
}

void GroundStation::Announce(const std::string& line) {
  absl::MutexLock lock(&mutex_);
  Tell(line, /*announce=*/true);
}

void GroundStation::Say(const std::string& line) {
  absl::MutexLock lock(&mutex_);
  Tell(line, /*announce=*/false);
}

void GroundStation::Stop() {
  absl::MutexLock lock(&mutex_);
  stopping_ = true;
  for (grpc::ClientContext* context : contexts_) context->TryCancel();
  for (SessionFollower* follower : followers_) follower->Stop();
}

void GroundStation::Register(SessionFollower* follower) {
  absl::MutexLock lock(&mutex_);
  followers_.insert(follower);
  if (stopping_) follower->Stop();
}

void GroundStation::Unregister(SessionFollower* follower) {
  absl::MutexLock lock(&mutex_);
  followers_.erase(follower);
}

bool GroundStation::Track(grpc::ClientContext* context) {
  absl::MutexLock lock(&mutex_);
  if (stopping_) return false;
  contexts_.insert(context);
  return true;
}

void GroundStation::Untrack(grpc::ClientContext* context) {
  absl::MutexLock lock(&mutex_);
  contexts_.erase(context);
}

}  // namespace uavtrack::client
