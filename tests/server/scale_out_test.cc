// Several replicas of the service: session ids that name their owner, the
// advertised address (flag, environment, bound port), the refusal a replica
// gives for another's session, and a client that follows it between two
// real server processes on loopback.
#include <optional>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/client/service_client.h"
#include "lib/wire/scan_codec.h"
#include "server/perception_service_impl.h"
#include "server/server_options.h"
#include "server/session_id.h"
#include "server/session_registry.h"
#include "tests/server/test_server.h"
#include "tests/testing/child_process.h"

namespace uavtrack::server {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;

// --- Ids and addresses -------------------------------------------------------

TEST(SessionIdTest, CarriesItsOwnerAndGivesItBack) {
  for (const std::string owner : {"10.0.0.7:50051", "127.0.0.1:1", "[::1]:50051", "[fd00::7]:65535",
                                  "uavtrack-1.uavtrack.perception.svc.cluster.local:50051"}) {
    SCOPED_TRACE(owner);
    const std::string id = MakeSessionId("s1-7e628660", owner);
    EXPECT_EQ(id, "s1-7e628660@" + owner);
    EXPECT_EQ(OwnerOfSessionId(id), owner);
  }
  // Without an owner (a registry with no address) the id is the local part.
  EXPECT_EQ(MakeSessionId("s1-7e628660", ""), "s1-7e628660");
  EXPECT_EQ(OwnerOfSessionId("s1-7e628660"), "");
}

// A client can send any id: what follows "@" is an owner only when it is an
// address a client could dial, so a refusal never echoes junk (or
// characters gRPC metadata cannot carry) as a place to connect to.
TEST(SessionIdTest, NamesNoOwnerWhenThePartAfterTheAtIsNoAddress) {
  for (const std::string id : {"s1@", "s1@host", "s1@:50051", "s1@host:0", "s1@host:65536", "s1@host:5x",
                               "s1@host:-1", "s1@host:+1", "s1@ho st:1", "s1@host:1@other:2", "s1@[::1",
                               "s1@[::1]", "s1@[zz]:1", "s1@[]:1", "s1@host\n:1", "s1@h\xc3\xa9:1", "@"}) {
    SCOPED_TRACE(id);
    EXPECT_EQ(OwnerOfSessionId(id), "");
  }
}

TEST(ReplicaAddressTest, AcceptsHostAndPortAndSaysWhatIsWrongOtherwise) {
  EXPECT_TRUE(ValidateReplicaAddress("10.0.0.7:50051").ok());
  EXPECT_TRUE(ValidateReplicaAddress("[::1]:50051").ok());
  EXPECT_TRUE(ValidateReplicaAddress("uavtrack-0.uavtrack.default.svc.cluster.local:50051").ok());
  const auto message = [](const std::string& address) {
    const absl::Status status = ValidateReplicaAddress(address);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << address;
    return std::string(status.message());
  };
  EXPECT_THAT(message(""), HasSubstr("empty"));
  EXPECT_THAT(message("10.0.0.7"), HasSubstr("<host>:<port>"));
  EXPECT_THAT(message("10.0.0.7:0"), HasSubstr("1 to 65535"));
  EXPECT_THAT(message(":50051"), HasSubstr("no host"));
  EXPECT_THAT(message("a@b:50051"), HasSubstr("letters, digits"));
  EXPECT_THAT(message("[::1:50051"), HasSubstr("brackets"));
  EXPECT_THAT(message(std::string(300, 'a') + ":1"), HasSubstr("too long"));
}

TEST(AdvertiseAddressTest, DefaultsToTheListeningAddressWithTheBoundPort) {
  EXPECT_EQ(DefaultAdvertiseAddress("127.0.0.1:0", 4242), "127.0.0.1:4242");
  EXPECT_EQ(DefaultAdvertiseAddress("localhost:50051", 50051), "localhost:50051");
  EXPECT_EQ(DefaultAdvertiseAddress("[::]:0", 4242), "[::]:4242");
  // Nothing a client elsewhere could dial.
  EXPECT_EQ(DefaultAdvertiseAddress("unix:/tmp/uavtrack.sock", 1), "");
  EXPECT_EQ(DefaultAdvertiseAddress("a@b:0", 4242), "");
}

TEST(AdvertiseAddressTest, TheFlagWinsOverTheEnvironment) {
  EXPECT_EQ(AdvertiseAddressFrom("flag.example:1", "env.example:2"), "flag.example:1");
  EXPECT_EQ(AdvertiseAddressFrom("", "env.example:2"), "env.example:2");
  EXPECT_EQ(AdvertiseAddressFrom("", nullptr), "");
  EXPECT_EQ(AdvertiseAddressFrom("", ""), "");  // set but empty: as unset
}

TEST(AdvertiseAddressTest, OptionsRefuseAnAddressClientsCouldNotDial) {
  ServerOptions options;
  options.advertise_address = "replica-0";
  absl::Status status = ValidateServerOptions(options);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("advertise_address"));
  // Without one, the listening address must do.
  options.advertise_address = "";
  options.address = "unix:/tmp/uavtrack.sock";
  status = ValidateServerOptions(options);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("set advertise_address"));
  options.advertise_address = "10.0.0.7:50051";
  EXPECT_TRUE(ValidateServerOptions(options).ok());
}

// --- One replica -------------------------------------------------------------

TEST(SessionRegistryOwnerTest, AnotherReplicasIdIsRefusedNamingItsOwnerAndAnUnknownOwnIdIsNotFound) {
  SessionRegistry registry(RegistryLimits{}, nullptr);
  registry.SetOwner("10.0.0.8:50051");
  auto mine = registry.Create(v1::SessionConfig());
  ASSERT_TRUE(mine.ok());
  EXPECT_THAT((*mine)->id(), EndsWith("@10.0.0.8:50051"));
  EXPECT_TRUE(registry.Find((*mine)->id(), (*mine)->token()).ok());

  const std::string theirs = "s1-7e628660@10.0.0.7:50051";
  for (const std::string& token : {(*mine)->token(), std::string()}) {
    // The token is the owner's to check: any token gets the same answer.
    const absl::Status found = registry.Find(theirs, token).status();
    EXPECT_EQ(found.code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_THAT(found.message(), HasSubstr("is owned by replica 10.0.0.7:50051, not this one (10.0.0.8:50051)"));
    EXPECT_THAT(found.message(), HasSubstr("connect there"));
    EXPECT_EQ(registry.Close(theirs, token).code(), absl::StatusCode::kFailedPrecondition);
  }
  for (const std::string id : {"s9-00000000@10.0.0.8:50051", "s9-00000000", "s9-00000000@not an address"}) {
    SCOPED_TRACE(id);
    const absl::Status found = registry.Find(id, (*mine)->token()).status();
    EXPECT_EQ(found.code(), absl::StatusCode::kNotFound);
    EXPECT_THAT(found.message(), HasSubstr("no such session"));
  }
}

// With port 0 the advertised address is the port really bound, not ":0".
TEST(PerceptionServerOwnerTest, APortZeroServerAdvertisesItsBoundPort) {
  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  EXPECT_EQ(server.server()->advertise_address(), server.address());
  const v1::CreateSessionResponse session = server.Create();
  EXPECT_EQ(session.owner_address(), server.address());
  EXPECT_THAT(session.session_id(), EndsWith("@" + server.address()));
  EXPECT_TRUE(server.WaitForLog("advertised as " + server.address()));
}

TEST(PerceptionServerOwnerTest, AGivenAdvertiseAddressIsWhatSessionsCarry) {
  ServerOptions options;
  options.advertise_address = "uavtrack-1.uavtrack.perception.svc.cluster.local:50051";
  TestServer server(options);
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse session = server.Create();
  EXPECT_EQ(session.owner_address(), options.advertise_address);
  EXPECT_EQ(session.session_id().substr(session.session_id().find('@') + 1), options.advertise_address);
  // Its sessions are still found under their ids.
  EXPECT_EQ(server.Stats(session).scans(), 0);
}


// --- Two replicas, two processes ---------------------------------------------

// uavtrack_server as a child process on 127.0.0.1:0, its environment
// without UAVTRACK_ADVERTISE_ADDRESS unless `environment` sets it.
class Replica {
 public:
  explicit Replica(std::vector<std::string> flags = {}, const std::string& environment = "")
      : child_(Command(std::move(flags), environment)) {
    if (!child_.running()) return;
    const std::optional<std::string> line = child_.ReadLine();
    if (!line.has_value() || line->rfind("listening on port ", 0) != 0) return;
    address_ = "127.0.0.1:" + line->substr(line->rfind(' ') + 1);
    stub_ = v1::PerceptionService::NewStub(grpc::CreateChannel(address_, grpc::InsecureChannelCredentials()));
  }

  bool serving() const { return stub_ != nullptr; }
  // Where it listens (loopback, the bound port).
  const std::string& address() const { return address_; }
  v1::PerceptionService::Stub& stub() { return *stub_; }
  std::string Stderr() const { return child_.Stderr(); }

 private:
  static std::vector<std::string> Command(std::vector<std::string> flags, const std::string& environment) {
    // env(1): the test's own environment stays untouched (setenv in a
    // process with gRPC threads is a race), and a variable set where the
    // tests run cannot leak into the replicas.
    std::vector<std::string> argv = {"/usr/bin/env", "-u", kAdvertiseAddressEnv};
    if (!environment.empty()) argv.push_back(environment);
    argv.push_back(UAVTRACK_SERVER_BIN);
    argv.push_back("--address=127.0.0.1:0");
    argv.push_back("--shutdown_grace=1s");
    for (std::string& flag : flags) argv.push_back(std::move(flag));
    return argv;
  }

  testing_util::ChildProcess child_;
  std::string address_;
  std::unique_ptr<v1::PerceptionService::Stub> stub_;
};

v1::CreateSessionResponse AsResponse(const client::SessionTicket& ticket) {
  v1::CreateSessionResponse response;
  response.set_session_id(ticket.session_id);
  response.set_access_token(ticket.access_token);
  response.set_owner_address(ticket.owner_address);
  return response;
}

v1::SessionConfig SessionOfPresetA() {
  v1::SessionConfig config;
  *config.mutable_detector() = *config::DetectorPreset("A_s");
  return config;
}

TEST(ScaleOutTest, TheEnvironmentSetsTheAdvertisedAddressUnlessTheFlagDoes) {
  const std::string from_environment = "uavtrack-0.uavtrack.perception.svc.cluster.local:50051";
  Replica environment_only({}, std::string(kAdvertiseAddressEnv) + "=" + from_environment);
  Replica both({"--advertise_address=uavtrack-1.uavtrack.perception.svc.cluster.local:50051"},
               std::string(kAdvertiseAddressEnv) + "=" + from_environment);
  ASSERT_TRUE(environment_only.serving());
  ASSERT_TRUE(both.serving());
  absl::StatusOr<client::SessionTicket> ticket = client::CreateSession(environment_only.stub(), SessionOfPresetA());
  ASSERT_TRUE(ticket.ok()) << ticket.status();
  EXPECT_EQ(ticket->owner_address, from_environment);
  ticket = client::CreateSession(both.stub(), SessionOfPresetA());
  ASSERT_TRUE(ticket.ok()) << ticket.status();
  EXPECT_EQ(ticket->owner_address, "uavtrack-1.uavtrack.perception.svc.cluster.local:50051");
}

TEST(ScaleOutTest, ABadAdvertiseAddressIsAnErrorBeforeAnythingListens) {
  testing_util::ChildProcess child(
      {UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--advertise_address=uavtrack-0 :50051"});
  ASSERT_TRUE(child.running());
  EXPECT_EQ(child.ReadLine(), std::nullopt);
  EXPECT_EQ(child.Wait(), 1);
  EXPECT_THAT(child.Stderr(), HasSubstr("advertise_address"));
}

// Scale-out end to end: a session made on replica A, its client sent to
// replica B (as a load-balanced Service name would), told by B where the
// session lives, and following that to A, where a ground station gets the
// frame of the scan it streams.
TEST(ScaleOutTest, AClientSentToTheWrongReplicaFollowsTheOwnerItNames) {
  Replica a;
  Replica b;
  ASSERT_TRUE(a.serving());
  ASSERT_TRUE(b.serving());
  ASSERT_NE(a.address(), b.address());

  absl::StatusOr<client::SessionTicket> ticket = client::CreateSession(a.stub(), SessionOfPresetA());
  ASSERT_TRUE(ticket.ok()) << ticket.status();
  EXPECT_EQ(ticket->owner_address, a.address());
  EXPECT_THAT(ticket->session_id, EndsWith("@" + a.address()));

  // Every call naming the session, on B: refused, naming A, whatever the
  // token (B cannot check it).
  const v1::CreateSessionResponse session = AsResponse(*ticket);
  v1::CreateSessionResponse wrong_token = session;
  wrong_token.set_access_token("not-the-token");
  for (const v1::CreateSessionResponse& named : {session, wrong_token}) {
    std::vector<std::pair<std::string, std::string>> owners;  // RPC, OwnerOf
    {
      grpc::ClientContext context;
      TestServer::Authorize(context, named.access_token());
      v1::SessionRef ref;
      ref.set_session_id(named.session_id());
      v1::SessionInfo info;
      const grpc::Status status = b.stub().GetSession(&context, ref, &info);
      EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
      EXPECT_THAT(status.error_message(), HasSubstr("is owned by replica " + a.address()));
      EXPECT_THAT(status.error_message(), HasSubstr("not this one (" + b.address() + ")"));
      EXPECT_EQ(client::FromGrpc(status, "GetSession").code(), absl::StatusCode::kFailedPrecondition);
      owners.emplace_back("GetSession", client::OwnerOf(status, context));
    }
    {
      grpc::ClientContext context;
      TestServer::Authorize(context, named.access_token());
      v1::SessionRef ref;
      ref.set_session_id(named.session_id());
      v1::SessionStatsMessage stats;
      const grpc::Status status = b.stub().GetStats(&context, ref, &stats);
      owners.emplace_back("GetStats", client::OwnerOf(status, context));
    }
    {
      Subscriber subscriber(b.stub(), named);
      const grpc::Status status = subscriber.Finish();
      owners.emplace_back("SubscribeTracks", client::OwnerOf(status, subscriber.context));
    }
    {
      Publisher publisher(b.stub(), named);
      const grpc::Status status = publisher.Finish();
      owners.emplace_back("PublishScans", client::OwnerOf(status, publisher.context));
    }
    {
      grpc::ClientContext context;
      TestServer::Authorize(context, named.access_token());
      auto stream = b.stub().Process(&context);
      v1::ProcessRequest first;
      first.mutable_session()->set_session_id(named.session_id());
      stream->Write(first);
      stream->WritesDone();
      v1::TrackFrame ignored;
      while (stream->Read(&ignored)) {
      }
      const grpc::Status status = stream->Finish();
      owners.emplace_back("Process", client::OwnerOf(status, context));
    }
    {
      grpc::ClientContext context;
      TestServer::Authorize(context, named.access_token());
      v1::SessionRef ref;
      ref.set_session_id(named.session_id());
      v1::CloseSessionResponse closed;
      const grpc::Status status = b.stub().CloseSession(&context, ref, &closed);
      owners.emplace_back("CloseSession", client::OwnerOf(status, context));
    }
    for (const auto& [rpc, owner] : owners) EXPECT_EQ(owner, a.address()) << rpc;
  }
  // B's own unknown ids are simply not found, with no owner to follow.
  {
    grpc::ClientContext context;
    v1::SessionRef ref;
    ref.set_session_id("s9-00000000@" + b.address());
    v1::SessionInfo info;
    const grpc::Status status = b.stub().GetSession(&context, ref, &info);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_EQ(client::OwnerOf(status, context), "");
  }

  // The ground station, sent to B, follows the owner it is given...
  std::string owner;
  {
    Subscriber misdirected(b.stub(), session);
    const grpc::Status status = misdirected.Finish();
    owner = client::OwnerOf(status, misdirected.context);
  }
  ASSERT_EQ(owner, a.address());
  client::ConnectionOptions connection;
  connection.address = owner;
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = client::OpenChannel(connection);
  ASSERT_TRUE(channel.ok()) << channel.status();
  std::unique_ptr<v1::PerceptionService::Stub> owner_stub = v1::PerceptionService::NewStub(*channel);
  Subscriber subscriber(*owner_stub, session);
  // ...and so does the producer, streaming a scan there.
  const sim::SimFrame scan = SimulatedScans(1)[0];
  {
    Publisher publisher(*owner_stub, session);
    ASSERT_TRUE(publisher.Send(wire::EncodeScan(scan.scan, scan.sensor_pose)));
    const grpc::Status published = publisher.Finish();
    ASSERT_TRUE(published.ok()) << published.error_message();
    EXPECT_EQ(publisher.response.scans_accepted(), 1);
  }
  // A late joiner gets the latest frame first: the subscriber gets this
  // frame whether it joined before or after the scan was processed.
  v1::TrackFrame frame;
  ASSERT_TRUE(subscriber.Read(&frame));
  EXPECT_EQ(frame.t_ns(), scan.scan.t_ns);
  EXPECT_EQ(frame.sensor_id(), scan.scan.sensor_id);

  // The session is A's alone: B never heard of it, A closes it.
  EXPECT_THAT(a.Stderr(), HasSubstr("session " + session.session_id() + ": created"));
  EXPECT_THAT(b.Stderr(), ::testing::Not(HasSubstr("session " + session.session_id() + ":")));
  EXPECT_TRUE(client::CloseSession(*owner_stub, *ticket).ok());
  EXPECT_EQ(subscriber.Finish().error_code(), grpc::StatusCode::CANCELLED);
}

TEST(ScaleOutTest, TicketFilesKeepTheOwnerAndTwoFieldFilesStillRead) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/scale_out_ticket";
  const client::SessionTicket ticket{"s1-7e628660@127.0.0.1:50051", "0123abcd", "127.0.0.1:50051"};
  ASSERT_TRUE(client::WriteTicket(path, ticket).ok());
  absl::StatusOr<client::SessionTicket> read = client::ReadTicket(path);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->session_id, ticket.session_id);
  EXPECT_EQ(read->access_token, ticket.access_token);
  EXPECT_EQ(read->owner_address, ticket.owner_address);
  // A ticket of an older client: id and token only.
  ASSERT_TRUE(client::WriteTicket(path, client::SessionTicket{"s1-7e628660", "0123abcd"}).ok());
  read = client::ReadTicket(path);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->session_id, "s1-7e628660");
  EXPECT_EQ(read->owner_address, "");
}

}  // namespace
}  // namespace uavtrack::server
