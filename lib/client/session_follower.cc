#include "lib/client/session_follower.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace uavtrack::client {

SessionFollower::SessionFollower(std::string ticket_path, ConnectionFor connection, Notify notify,
                                 FollowOptions options)
    : ticket_path_(std::move(ticket_path)),
      connection_(std::move(connection)),
      notify_(notify ? std::move(notify) : [](const std::string&) {}),
      options_(options),
      backoff_(options.initial_backoff) {}

absl::Status SessionFollower::Dial(const ConnectionOptions& connection) {
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = OpenChannel(connection);
  if (!channel.ok()) return channel.status();
  channel_ = *std::move(channel);
  stub_ = v1::PerceptionService::NewStub(channel_);
  return absl::OkStatus();
}

absl::Status SessionFollower::Open() {
  absl::StatusOr<SessionTicket> ticket = ReadTicket(ticket_path_);
  if (!ticket.ok()) return ticket.status();
  ticket_ = *std::move(ticket);
  return Dial(connection_(ticket_));
}

void SessionFollower::Reached() {
  ever_reached_ = true;
  backoff_ = options_.initial_backoff;
}

bool SessionFollower::FollowNewTicket() {
  absl::StatusOr<SessionTicket> again = ReadTicket(ticket_path_);
  if (!again.ok() || again->session_id == ticket_.session_id) return false;
  if (!Dial(connection_(*again)).ok()) return false;
  ticket_ = *std::move(again);
  return true;
}

void SessionFollower::WaitBackoff() {
  absl::MutexLock lock(&mutex_);
  const absl::Time until = absl::Now() + absl::FromChrono(backoff_);
  mutex_.AwaitWithDeadline(absl::Condition(&stopping_), until);
  backoff_ = std::min(backoff_ * 2, options_.max_backoff);
}

SessionFollower::Decision SessionFollower::After(const grpc::Status& status, const grpc::ClientContext& context) {
  if (stopped()) return {Next::kDone, absl::OkStatus()};
  const std::string id = ticket_.session_id;
  if (const std::string ended = SessionEndedReason(status, context); !ended.empty()) {
    notify_(absl::StrCat("session ", id, " ended (", ended, "): ", status.error_message()));
    return {Next::kDone, absl::OkStatus()};
  }
  if (const std::string owner = OwnerOf(status, context); !owner.empty()) {
    ConnectionOptions there = connection_(ticket_);
    there.address = owner;
    if (absl::Status dialled = Dial(there); !dialled.ok()) return {Next::kFail, dialled};
    notify_(absl::StrCat("session ", id, " is owned by replica ", owner, ": following it there"));
    return {Next::kRetry, absl::OkStatus()};
  }
  const bool unknown = status.error_code() == grpc::StatusCode::NOT_FOUND ||
                       status.error_code() == grpc::StatusCode::PERMISSION_DENIED;
  if (unknown && !ever_reached_) return {Next::kFail, FromGrpc(status, "session " + id)};
  if (unknown && FollowNewTicket()) {
    notify_(absl::StrCat("following session ", ticket_.session_id, " (new in ", ticket_path_, ")"));
    return {Next::kRetry, absl::OkStatus()};
  }
  notify_(unknown ? absl::StrCat("session ", id, " is gone from the server (", status.error_message(),
                                 "); waiting for a new one in ", ticket_path_, "; reconnecting in ", backoff_.count(),
                                 " ms")
                  : absl::StrCat("server unavailable for session ", id, " (", status.error_message(),
                                 "); reconnecting in ", backoff_.count(), " ms"));
  WaitBackoff();
  return {stopped() ? Next::kDone : Next::kRetry, absl::OkStatus()};
}

void SessionFollower::Stop() {
  absl::MutexLock lock(&mutex_);
  stopping_ = true;
}

bool SessionFollower::stopped() const {
  absl::MutexLock lock(&mutex_);
  return stopping_;
}

}  // namespace uavtrack::client
