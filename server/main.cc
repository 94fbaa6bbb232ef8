// uavtrack_server: the perception service (a first slice: CreateSession,
// CloseSession, Process). Binds --address, serves until SIGINT/SIGTERM.
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/flags/flag.h"
#include "lib/cli/command_line.h"
#include "server/perception_service_impl.h"

ABSL_FLAG(std::string, address, "127.0.0.1:50051",
          "Address to listen on (host:port); port 0 picks a free one and prints it.");
ABSL_FLAG(int, max_sessions, 64, "Sessions hosted at once; CreateSession past it is RESOURCE_EXHAUSTED.");

namespace {

constexpr char kUsage[] =
    "uavtrack_server [--address 127.0.0.1:50051] [--max_sessions 64]\n\n"
    "Serves the uavtrack perception service (proto/uavtrack/v1/perception_service.proto) without TLS:\n"
    "bind it to loopback or a trusted network. Prints the bound address; exits 0 on SIGINT/SIGTERM.";



extern "C" void Stop(int) {
  // Shutdown from a signal handler is not async-signal-safe; a real server
  // does it from a watcher thread (issue 5). This slice exits directly.
  std::_Exit(0);
}

}  // namespace

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, kUsage);
  if (absl::GetFlag(FLAGS_max_sessions) < 1) {
    return uavtrack::cli::ReportError(absl::InvalidArgumentError("--max_sessions must be >= 1"));
  }
  uavtrack::server::PerceptionServiceImpl service(absl::GetFlag(FLAGS_max_sessions));
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(absl::GetFlag(FLAGS_address), grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    return uavtrack::cli::ReportError(absl::UnavailableError("cannot listen on " + absl::GetFlag(FLAGS_address)));
  }

  std::signal(SIGINT, Stop);
  std::signal(SIGTERM, Stop);
  std::printf("listening on port %d\n", port);
  std::fflush(stdout);
  server->Wait();
  return 0;
}
