// The follow-the-session protocol against a real server on loopback: each
// outcome of a call is produced for real (a closed session, an unknown one,
// a server that is not there), and the follower's decision checked.
#include "lib/client/session_follower.h"

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/test_server.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::client {
namespace {

using ::testing::HasSubstr;
using Next = SessionFollower::Next;

SessionTicket TicketOf(const v1::CreateSessionResponse& session, const std::string& owner) {
  return SessionTicket{session.session_id(), session.access_token(), owner};
}

SessionFollower::ConnectionFor Plain() {
  return [](const SessionTicket& ticket) {
    ConnectionOptions options;
    options.address = ticket.owner_address;
    return options;
  };
}

FollowOptions Quick() {
  FollowOptions options;
  options.initial_backoff = std::chrono::milliseconds(1);
  options.max_backoff = std::chrono::milliseconds(4);
  return options;
}

// GetStats of the followed session: a call whose status and trailing
// metadata the follower judges.
SessionFollower::Decision CallAndDecide(SessionFollower& follower) {
  grpc::ClientContext context;
  Authorize(context, follower.ticket());
  v1::SessionRef ref;
  ref.set_session_id(follower.ticket().session_id);
  v1::SessionStatsMessage stats;
  const grpc::Status status = follower.stub().GetStats(&context, ref, &stats);
  return follower.After(status, context);
}

class SessionFollowerTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_NE(server_.server(), nullptr); }
  std::string WriteTicketFor(const v1::CreateSessionResponse& session) {
    EXPECT_TRUE(WriteTicket(path_, TicketOf(session, server_.address())).ok());
    return path_;
  }

  server::TestServer server_;
  const std::string path_ = testing_util::MakeTempDir() + "/ticket";
  std::vector<std::string> said_;
  SessionFollower::Notify say_ = [this](const std::string& line) { said_.push_back(line); };
};

TEST_F(SessionFollowerTest, AnUnknownSessionBeforeItWasEverReachedIsAnError) {
  v1::CreateSessionResponse made = server_.Create();
  made.set_session_id("s0-00000000");  // never created
  SessionFollower follower(WriteTicketFor(made), Plain(), say_, Quick());
  ASSERT_TRUE(follower.Open().ok());
  const SessionFollower::Decision decision = CallAndDecide(follower);
  EXPECT_EQ(decision.next, Next::kFail);
  EXPECT_EQ(decision.error.code(), absl::StatusCode::kNotFound);
}

TEST_F(SessionFollowerTest, AClosedSessionEndsTheFollowing) {
  const v1::CreateSessionResponse made = server_.Create();
  SessionFollower follower(WriteTicketFor(made), Plain(), say_, Quick());
  ASSERT_TRUE(follower.Open().ok());
  grpc::ClientContext context;
  Authorize(context, follower.ticket());
  v1::SessionRef ref;
  ref.set_session_id(made.session_id());
  auto reader = follower.stub().SubscribeTracks(&context, ref);
  reader->WaitForInitialMetadata();
  follower.Reached();
  ASSERT_TRUE(CloseSession(follower.stub(), follower.ticket()).ok());
  v1::TrackFrame frame;
  while (reader->Read(&frame)) {
  }
  const SessionFollower::Decision decision = follower.After(reader->Finish(), context);
  EXPECT_EQ(decision.next, Next::kDone);
  ASSERT_EQ(said_.size(), 1u);
  EXPECT_THAT(said_[0], HasSubstr("ended (closed)"));
}

// The server lost the session (it restarted): a new one written to the
// ticket file is followed at once; without one, the follower waits.
TEST_F(SessionFollowerTest, AfterTheSessionIsGoneANewTicketIsFollowed) {
  const v1::CreateSessionResponse first = server_.Create();
  SessionFollower follower(WriteTicketFor(first), Plain(), say_, Quick());
  ASSERT_TRUE(follower.Open().ok());
  follower.Reached();
  ASSERT_TRUE(CloseSession(follower.stub(), follower.ticket()).ok());
  SessionFollower::Decision decision = CallAndDecide(follower);  // NOT_FOUND, the file unchanged
  EXPECT_EQ(decision.next, Next::kRetry);
  EXPECT_EQ(follower.ticket().session_id, first.session_id());
  EXPECT_THAT(said_.back(), HasSubstr("waiting for a new one"));

  const v1::CreateSessionResponse second = server_.Create();
  WriteTicketFor(second);
  decision = CallAndDecide(follower);
  EXPECT_EQ(decision.next, Next::kRetry);
  EXPECT_EQ(follower.ticket().session_id, second.session_id());
  EXPECT_THAT(said_.back(), HasSubstr("following session " + second.session_id()));
  decision = CallAndDecide(follower);  // the new session answers
  EXPECT_EQ(decision.next, Next::kRetry);  // an OK call is no end either
}

TEST_F(SessionFollowerTest, AnUnreachableServerIsRetriedUntilStopped) {
  const v1::CreateSessionResponse made = server_.Create();
  // Nothing listens on the port of a server that has stopped.
  server::TestServer gone;
  ASSERT_NE(gone.server(), nullptr);
  const std::string address = gone.address();
  gone.server()->Shutdown();
  ASSERT_TRUE(WriteTicket(path_, TicketOf(made, address)).ok());
  SessionFollower follower(path_, Plain(), say_, Quick());
  ASSERT_TRUE(follower.Open().ok());
  SessionFollower::Decision decision = CallAndDecide(follower);
  EXPECT_EQ(decision.next, Next::kRetry);
  EXPECT_THAT(said_.back(), HasSubstr("server unavailable"));
  EXPECT_THAT(said_.back(), HasSubstr("reconnecting in 1 ms"));
  CallAndDecide(follower);
  EXPECT_THAT(said_.back(), HasSubstr("reconnecting in 2 ms"));  // doubling
  follower.Stop();
  decision = CallAndDecide(follower);
  EXPECT_EQ(decision.next, Next::kDone);
}

}  // namespace
}  // namespace uavtrack::client
