// uavtrack_session: creates, lists and closes sessions of uavtrack_server,
// so that the programs feeding and reading one session can share its ticket.
#include <cstdio>
#include <string>

#include "absl/flags/flag.h"
#include "client/connection_flags.h"
#include "client/session_config_flags.h"
#include "lib/cli/command_line.h"

ABSL_FLAG(std::string, create, "", "Create a session and write its ticket (id and token) to this file (0600).");
ABSL_FLAG(std::string, close, "", "Close the session of this ticket file.");
ABSL_FLAG(bool, list, false, "List the server's sessions (ids and sensors; no tokens), or say there are none.");

namespace {

constexpr char kUsage[] =
    "uavtrack_session --create ticket [--preset S1 | --detector_config F] [--tracker_config F]\n"
    "uavtrack_session --close ticket\n"
    "uavtrack_session --list\n\n"
    "Session management for uavtrack_server. A ticket file holds \"<session_id> <access_token> <owner>\"\n"
    "(owner: the replica that hosts the session, where the other programs connect); give it to\n"
    "uavtrack_replay, uavtrack_livox_bridge and uavtrack_ground_station with --ticket. --list prints one line\n"
    "per session, or \"no sessions on SERVER\". Exit 0 on success, 1 on a usage error or when the server\n"
    "refuses or cannot be reached (its status printed).";

int Run() {
  using namespace uavtrack;
  const int actions =
      !absl::GetFlag(FLAGS_create).empty() + !absl::GetFlag(FLAGS_close).empty() + absl::GetFlag(FLAGS_list);
  if (actions != 1) return cli::ReportError(absl::InvalidArgumentError("give one of --create, --close, --list"));
  if (!absl::GetFlag(FLAGS_close).empty()) {
    absl::StatusOr<client::SessionTicket> ticket = client::ReadTicket(absl::GetFlag(FLAGS_close));
    if (!ticket.ok()) return cli::ReportError(ticket.status());
    // To the replica that owns the session.
    absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = client::OpenChannel(client::ConnectionFromFlags(&*ticket));
    if (!channel.ok()) return cli::ReportError(channel.status());
    if (absl::Status s = client::CloseSession(*v1::PerceptionService::NewStub(*channel), *ticket); !s.ok()) {
      return cli::ReportError(s);
    }
    std::printf("closed session %s\n", ticket->session_id.c_str());
    return 0;
  }
  const client::ConnectionOptions connection = client::ConnectionFromFlags();
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = client::OpenChannel(connection);
  if (!channel.ok()) return cli::ReportError(channel.status());
  auto stub = v1::PerceptionService::NewStub(*channel);
  if (!absl::GetFlag(FLAGS_create).empty()) {
    absl::StatusOr<v1::SessionConfig> config = client::SessionConfigFromFlags();
    if (!config.ok()) return cli::ReportError(config.status());
    absl::StatusOr<client::SessionTicket> ticket = client::CreateSession(*stub, *config);
    if (!ticket.ok()) return cli::ReportError(ticket.status());
    if (absl::Status s = client::WriteTicket(absl::GetFlag(FLAGS_create), *ticket); !s.ok()) {
      return cli::ReportError(s);
    }
    std::printf("created session %s (ticket %s)\n", ticket->session_id.c_str(), absl::GetFlag(FLAGS_create).c_str());
    return 0;
  }
  grpc::ClientContext context;
  v1::ListSessionsResponse list;
  const grpc::Status status = stub->ListSessions(&context, v1::ListSessionsRequest(), &list);
  if (!status.ok()) return cli::ReportError(client::FromGrpc(status, "ListSessions"));
  // An empty list says so: silence would look like a hang or a failure.
  if (list.sessions().empty()) std::printf("no sessions on %s\n", connection.address.c_str());
  for (const v1::SessionInfo& info : list.sessions()) {
    std::printf("%s  expected sensors: %d\n", info.session_id().c_str(), info.config().expected_sensors_size());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, kUsage);
  return Run();
}
