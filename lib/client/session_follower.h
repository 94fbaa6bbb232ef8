// Following one session named by a ticket file across what happens to the
// server: the protocol every client shares. The replica that owns the
// session is dialled (the ticket names it); after a call on the session
// ends, the follower decides what comes next:
//   - the session ended (closed or expired, said in the trailing metadata):
//     done;
//   - the server does not know the session (NOT_FOUND, PERMISSION_DENIED):
//     an error before the session was ever reached (a wrong ticket); after,
//     the server restarted without it, so the ticket file is read again and
//     a new session in it is followed at once, else it is waited for;
//   - another replica owns it (FAILED_PRECONDITION with its address):
//     redial there at once;
//   - anything else (UNAVAILABLE, a call gRPC cut): the server is away;
//     retry after a back-off that doubles from initial_backoff up to
//     max_backoff and starts again once the session is reached.
// Stop() ends every wait at once, from any thread.
#ifndef UAVTRACK_CLIENT_SESSION_FOLLOWER_H_
#define UAVTRACK_CLIENT_SESSION_FOLLOWER_H_

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "lib/client/service_client.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

namespace uavtrack::client {

struct FollowOptions {
  std::chrono::milliseconds initial_backoff{500};
  std::chrono::milliseconds max_backoff{10'000};
};

class SessionFollower {
 public:
  // `connection` says how to reach the replica a ticket names (TLS files,
  // a fallback address): client programs build it from their flags.
  using ConnectionFor = std::function<ConnectionOptions(const SessionTicket&)>;
  // A line for the user about what happened and what comes next (stderr),
  // said before any wait.
  using Notify = std::function<void(const std::string& line)>;

  SessionFollower(std::string ticket_path, ConnectionFor connection, Notify notify, FollowOptions options = {});

  // Reads the ticket file and dials its session's replica. The file's
  // errors (NotFound, InvalidArgument naming it); a channel's.
  absl::Status Open();
  const SessionTicket& ticket() const { return ticket_; }
  // The channel to the replica owning the session, and a stub over it.
  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }
  v1::PerceptionService::Stub& stub() { return *stub_; }

  // The call reached the session (a subscription confirmed, a scan taken):
  // later refusals mean the server lost it, and the back-off starts again.
  void Reached();

  enum class Next {
    kDone,   // the session ended: stop following
    kRetry,  // call again (ticket() and stub() may name a new session or replica)
    kFail,   // give up with the returned error
  };
  struct Decision {
    Next next = Next::kRetry;
    absl::Status error;  // kFail
  };
  // What to do after a call on the session ended with `status` (its
  // `context` holds the trailing metadata). Waits the back-off before a
  // kRetry that needs one, unless stopped.
  Decision After(const grpc::Status& status, const grpc::ClientContext& context);

  // Ends every wait, now and later; After then answers kDone.
  void Stop();
  bool stopped() const;

 private:
  // Rereads the ticket file; true when it names another session, now
  // followed.
  bool FollowNewTicket();
  absl::Status Dial(const ConnectionOptions& connection);
  // Waits the back-off (or until Stop) and doubles it.
  void WaitBackoff();

  const std::string ticket_path_;
  const ConnectionFor connection_;
  const Notify notify_;
  const FollowOptions options_;
  SessionTicket ticket_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::PerceptionService::Stub> stub_;
  bool ever_reached_ = false;
  std::chrono::milliseconds backoff_;
  mutable absl::Mutex mutex_;
  bool stopping_ ABSL_GUARDED_BY(mutex_) = false;
};

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_SESSION_FOLLOWER_H_
