// What of deploy/ runs without a container engine: the image's entrypoint
// script and the systemd unit's command line start the real server, which
// then passes uavtrack_health_check; the manifests and the compose file are
// YAML (tests/deploy/yaml_subset.h) naming the port and the health services
// the server really serves; the Dockerfile installs what its HEALTHCHECK and
// ENTRYPOINT run; the ConfigMap's configs load and validate.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "absl/time/time.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/config/detector_config.h"
#include "lib/config/tracker_config.h"
#include "tests/deploy/yaml_subset.h"
#include "tests/testing/child_process.h"
#include "tests/testing/test_certificates.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

namespace uavtrack {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing_util::ChildProcess;
using testing_util::ParseYamlSubset;
using testing_util::YamlNode;

const std::string kDeployDir = UAVTRACK_DEPLOY_DIR;
// The paths the image and the unit install to (deploy/Dockerfile).
constexpr char kInstalledServer[] = "/opt/uavtrack/bin/uavtrack_server";
constexpr char kInstalledHealthCheck[] = "/opt/uavtrack/bin/uavtrack_health_check";
constexpr char kInstalledEntrypoint[] = "/opt/uavtrack/deploy/entrypoint.sh";
constexpr char kInstalledHealthScript[] = "/opt/uavtrack/deploy/health_check.sh";
// The clients image's copy of deploy/demo.sh (built under /opt/uavtrack-clients).
constexpr char kInstalledDemo[] = "/opt/uavtrack/deploy/demo.sh";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The port in "listening on port N..." (the server's first stdout line).
std::optional<std::string> ListeningPort(ChildProcess& server) {
  const std::optional<std::string> line = server.ReadLine();
  if (!line.has_value() || !absl::StartsWith(*line, "listening on port ")) return std::nullopt;
  std::string port(absl::StripPrefix(*line, "listening on port "));
  port = port.substr(0, port.find_first_not_of("0123456789"));
  return port;
}

struct HealthResult {
  int exit_code = -1;
  std::string out;  // first stdout line
  std::string err;
};

// Runs `argv`: its first line of output, exit code and stderr.
HealthResult RunCheck(const std::vector<std::string>& argv) {
  ChildProcess check(argv);
  HealthResult result;
  if (!check.running()) return result;
  result.out = check.ReadLine().value_or("");
  result.exit_code = check.Wait();
  result.err = check.Stderr();
  return result;
}

HealthResult RunHealthCheck(std::vector<std::string> argv) {
  argv.insert(argv.begin(), UAVTRACK_HEALTH_CHECK_BIN);
  return RunCheck(argv);
}

// deploy/health_check.sh (the image's HEALTHCHECK) with only the given
// environment, the build tree's uavtrack_health_check and a PATH.
HealthResult RunHealthScript(const std::vector<std::string>& environment) {
  std::vector<std::string> argv = {"/usr/bin/env", "-i", "PATH=/usr/bin:/bin",
                                   absl::StrCat("UAVTRACK_HEALTH_CHECK_BIN=", UAVTRACK_HEALTH_CHECK_BIN)};
  argv.insert(argv.end(), environment.begin(), environment.end());
  argv.push_back(kDeployDir + "/health_check.sh");
  return RunCheck(argv);
}

// The entrypoint with only the given environment (and a PATH), the way a
// container starts it: by its own path, through its shebang.
std::vector<std::string> EntrypointCommand(const std::vector<std::string>& environment) {
  std::vector<std::string> argv = {"/usr/bin/env", "-i", "PATH=/usr/bin:/bin",
                                   absl::StrCat("UAVTRACK_SERVER_BIN=", UAVTRACK_SERVER_BIN)};
  argv.insert(argv.end(), environment.begin(), environment.end());
  argv.push_back(kDeployDir + "/entrypoint.sh");
  return argv;
}

// --- the entrypoint ----------------------------------------------------------

TEST(EntrypointTest, StartsTheServerWhichPassesTheHealthCheckAndStopsOnSigterm) {
  ChildProcess server(EntrypointCommand({"UAVTRACK_ADDRESS=127.0.0.1:0", "UAVTRACK_SHUTDOWN_GRACE=1s"}));
  ASSERT_TRUE(server.running());
  const std::optional<std::string> port = ListeningPort(server);
  ASSERT_TRUE(port.has_value()) << server.Stderr();
  const std::string address = "127.0.0.1:" + *port;

  HealthResult health = RunHealthCheck({"--address", address});
  EXPECT_EQ(health.exit_code, 0) << health.err;
  EXPECT_EQ(health.out, "SERVING");
  health = RunHealthCheck({"--address", address, "--service", "uavtrack.v1.PerceptionService"});
  EXPECT_EQ(health.exit_code, 0) << health.err;
  EXPECT_EQ(health.out, "SERVING");

  // The script execs the server: the signal reaches the server itself,
  // which drains and exits 0 (a shell in between would die of it instead).
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
  EXPECT_THAT(server.Stderr(), HasSubstr("SIGTERM: shutting down"));
}

TEST(EntrypointTest, MapsTheEnvironmentToTheServersFlags) {
  ChildProcess server(EntrypointCommand({"UAVTRACK_ADDRESS=127.0.0.1:0", "UAVTRACK_MAX_SESSIONS=1",
                                         "UAVTRACK_IDLE_TIMEOUT=inf", "UAVTRACK_SHUTDOWN_GRACE=1s",
                                         "UAVTRACK_ADVERTISE_ADDRESS=uavtrack-server-0.example:50051",
                                         "UAVTRACK_METRICS_ADDRESS=127.0.0.1:0"}));
  ASSERT_TRUE(server.running());
  const std::optional<std::string> port = ListeningPort(server);
  ASSERT_TRUE(port.has_value()) << server.Stderr();
  // UAVTRACK_METRICS_ADDRESS became --metrics_address: the server says
  // where it serves GET /metrics only with that flag.
  EXPECT_THAT(server.ReadLine().value_or(""),
              testing::MatchesRegex("metrics at http://127\\.0\\.0\\.1:[0-9]+/metrics"));
  auto stub = v1::PerceptionService::NewStub(
      grpc::CreateChannel("127.0.0.1:" + *port, grpc::InsecureChannelCredentials()));
  v1::CreateSessionRequest request;
  v1::CreateSessionResponse first;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub->CreateSession(&context, request, &first).ok());
  }
  // UAVTRACK_ADVERTISE_ADDRESS stays in the environment, where the server
  // reads it: the session id names it as the owner.
  EXPECT_THAT(first.session_id(), testing::EndsWith("@uavtrack-server-0.example:50051"));
  // UAVTRACK_MAX_SESSIONS=1 became --max_sessions=1.
  v1::CreateSessionResponse second;
  grpc::ClientContext context;
  EXPECT_EQ(stub->CreateSession(&context, request, &second).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

TEST(EntrypointTest, ABadVariableIsTheServersErrorNamingTheFlag) {
  ChildProcess server(EntrypointCommand({"UAVTRACK_ADDRESS=127.0.0.1:0", "UAVTRACK_MAX_SESSIONS=0"}));
  ASSERT_TRUE(server.running());
  EXPECT_EQ(server.Wait(), 1);
  EXPECT_THAT(server.Stderr(), HasSubstr("max_sessions"));
}

TEST(EntrypointTest, AMissingServerBinaryIsAClearError) {
  ChildProcess script({"/usr/bin/env", "-i", "UAVTRACK_SERVER_BIN=/nonexistent/uavtrack_server",
                       kDeployDir + "/entrypoint.sh"});
  ASSERT_TRUE(script.running());
  EXPECT_EQ(script.Wait(), 127);
  EXPECT_THAT(script.Stderr(), HasSubstr("UAVTRACK_SERVER_BIN=/nonexistent/uavtrack_server is not an executable"));
}

TEST(EntrypointTest, TlsVariablesTurnOnMutualTls) {
  const testing_util::TestPki pki = testing_util::MakeTestPki();
  ASSERT_FALSE(pki.ca_cert.empty());
  const std::string dir = ::testing::TempDir() + "/entrypoint_tls";
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string ca = write("ca.pem", pki.ca_cert);
  ChildProcess server(EntrypointCommand({"UAVTRACK_ADDRESS=127.0.0.1:0", "UAVTRACK_SHUTDOWN_GRACE=1s",
                                         "UAVTRACK_TLS_CERT=" + write("server.pem", pki.server_cert),
                                         "UAVTRACK_TLS_KEY=" + write("server.key", pki.server_key),
                                         "UAVTRACK_TLS_CLIENT_CA=" + ca}));
  ASSERT_TRUE(server.running());
  const std::optional<std::string> port = ListeningPort(server);
  ASSERT_TRUE(port.has_value()) << server.Stderr();
  // The certificate names localhost and 127.0.0.1.
  const std::string address = "127.0.0.1:" + *port;
  HealthResult health = RunHealthCheck({"--address", address, "--tls_ca", ca, "--tls_cert",
                                        write("client.pem", pki.client_cert), "--tls_key",
                                        write("client.key", pki.client_key)});
  EXPECT_EQ(health.exit_code, 0) << health.err;
  EXPECT_EQ(health.out, "SERVING");
  // Without a client certificate the server refuses the handshake.
  health = RunHealthCheck({"--address", address, "--tls_ca", ca, "--timeout", "5s"});
  EXPECT_EQ(health.exit_code, 1);
  EXPECT_THAT(health.err, HasSubstr("UNAVAILABLE"));
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

// --- uavtrack_health_check alone ----------------------------------------------

// A loopback port nothing listens on: bound, then closed.
std::string StoppedAddress() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof(address);
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    close(fd);
    return "";
  }
  close(fd);
  return absl::StrCat("127.0.0.1:", ntohs(address.sin_port));
}

TEST(HealthCheckBinaryTest, AStoppedServerExitsOneWithAClearMessage) {
  const std::string address = StoppedAddress();
  ASSERT_FALSE(address.empty());
  const HealthResult health = RunHealthCheck({"--address", address});
  EXPECT_EQ(health.exit_code, 1);
  EXPECT_EQ(health.out, "");
  EXPECT_THAT(health.err, HasSubstr("error: " + address));
  EXPECT_THAT(health.err, HasSubstr("UNAVAILABLE"));
}

TEST(HealthCheckBinaryTest, AnUnknownServiceExitsOne) {
  ChildProcess server({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  ASSERT_TRUE(server.running());
  const std::optional<std::string> port = ListeningPort(server);
  ASSERT_TRUE(port.has_value()) << server.Stderr();
  const HealthResult health = RunHealthCheck({"--address", "127.0.0.1:" + *port, "--service", "no.such.Service"});
  EXPECT_EQ(health.exit_code, 1);
  EXPECT_THAT(health.err, HasSubstr("NOT_FOUND"));
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

TEST(HealthCheckBinaryTest, HelpDescribesItAndBadFlagsAreErrors) {
  ChildProcess help({UAVTRACK_HEALTH_CHECK_BIN, "--help"});
  ASSERT_TRUE(help.running());
  std::string text;
  while (std::optional<std::string> line = help.ReadLine()) text += *line + "\n";
  EXPECT_EQ(help.Wait(), 0);
  EXPECT_THAT(text, HasSubstr("grpc.health.v1.Health/Check"));
  EXPECT_THAT(text, HasSubstr("--tls_ca"));
  EXPECT_THAT(text, HasSubstr("--timeout"));

  HealthResult half_pair = RunHealthCheck({"--tls_ca", "/nonexistent", "--tls_cert", "c.pem"});
  EXPECT_EQ(half_pair.exit_code, 1);
  EXPECT_THAT(half_pair.err, HasSubstr("tls_cert and tls_key"));
  HealthResult zero = RunHealthCheck({"--timeout", "0s"});
  EXPECT_EQ(zero.exit_code, 1);
  EXPECT_THAT(zero.err, HasSubstr("--timeout"));
}

// --- the systemd unit ----------------------------------------------------------

struct SystemdUnit {
  // [Service] Key=value pairs; ExecStart only the active one.
  std::vector<std::pair<std::string, std::string>> service;
  std::string commented_tls_exec_start;  // the "#ExecStart=" alternative

  std::string Get(const std::string& key) const {
    for (const auto& [k, v] : service) {
      if (k == key) return v;
    }
    return "";
  }
};

SystemdUnit ReadUnit() {
  SystemdUnit unit;
  std::string section;
  for (absl::string_view line : absl::StrSplit(ReadFile(kDeployDir + "/systemd/uavtrack-server.service"), '\n')) {
    if (absl::StartsWith(line, "[")) section = std::string(line);
    if (section != "[Service]") continue;
    if (absl::StartsWith(line, "#ExecStart=")) unit.commented_tls_exec_start = std::string(line.substr(11));
    if (line.empty() || line[0] == '#' || line[0] == '[') continue;
    const size_t equals = line.find('=');
    if (equals == absl::string_view::npos) continue;
    unit.service.emplace_back(std::string(line.substr(0, equals)), std::string(line.substr(equals + 1)));
  }
  return unit;
}

// The command line with the installed binary replaced by the build tree's
// and the address by an ephemeral loopback one. systemd splits ExecStart at
// blanks (the unit quotes nothing).
std::vector<std::string> LocalCommand(const std::string& exec_start) {
  std::vector<std::string> argv = absl::StrSplit(exec_start, ' ', absl::SkipEmpty());
  if (argv.empty() || argv[0] != kInstalledServer) return {};
  argv[0] = UAVTRACK_SERVER_BIN;
  for (size_t i = 1; i < argv.size(); ++i) {
    if (argv[i] == "--address" && i + 1 < argv.size()) argv[i + 1] = "127.0.0.1:0";
    if (absl::StartsWith(argv[i], "--address=")) argv[i] = "--address=127.0.0.1:0";
  }
  return argv;
}

// The value of `--flag value` or `--flag=value` in argv, or "".
std::string FlagValue(const std::vector<std::string>& argv, const std::string& flag) {
  for (size_t i = 1; i < argv.size(); ++i) {
    if (argv[i] == flag && i + 1 < argv.size()) return argv[i + 1];
    if (absl::StartsWith(argv[i], flag + "=")) return argv[i].substr(flag.size() + 1);
  }
  return "";
}

TEST(SystemdUnitTest, ExecStartStartsTheServerWhichPassesTheHealthCheck) {
  const SystemdUnit unit = ReadUnit();
  const std::vector<std::string> argv = LocalCommand(unit.Get("ExecStart"));
  ASSERT_FALSE(argv.empty()) << "ExecStart must run " << kInstalledServer << ": " << unit.Get("ExecStart");
  EXPECT_EQ(FlagValue(argv, "--address"), "127.0.0.1:0") << "ExecStart must give --address";
  ChildProcess server(argv);
  ASSERT_TRUE(server.running());
  const std::optional<std::string> port = ListeningPort(server);
  ASSERT_TRUE(port.has_value()) << server.Stderr();
  const HealthResult health = RunHealthCheck({"--address", "127.0.0.1:" + *port});
  EXPECT_EQ(health.exit_code, 0) << health.err;
  EXPECT_EQ(health.out, "SERVING");
  server.Signal(SIGTERM);  // KillSignal
  EXPECT_EQ(server.Wait(), 0);
}

TEST(SystemdUnitTest, TheTlsAlternativeStartsWithCredentialsAndPassesAMutualTlsHealthCheck) {
  const SystemdUnit unit = ReadUnit();
  ASSERT_FALSE(unit.commented_tls_exec_start.empty());
  const testing_util::TestPki pki = testing_util::MakeTestPki();
  ASSERT_FALSE(pki.ca_cert.empty());
  // What systemd's LoadCredential= lines make: the files in the
  // service's $CREDENTIALS_DIRECTORY, under the names the unit gives.
  const std::string credentials = ::testing::TempDir() + "/systemd_credentials";
  std::filesystem::create_directories(credentials);
  std::ofstream(credentials + "/server.pem") << pki.server_cert;
  std::ofstream(credentials + "/server.key") << pki.server_key;
  std::ofstream(credentials + "/clients-ca.pem") << pki.ca_cert;
  std::ofstream(credentials + "/client.pem") << pki.client_cert;
  std::ofstream(credentials + "/client.key") << pki.client_key;
  const std::vector<std::string> argv = LocalCommand(
      absl::StrReplaceAll(unit.commented_tls_exec_start, {{"${CREDENTIALS_DIRECTORY}", credentials}}));
  ASSERT_FALSE(argv.empty());
  ChildProcess server(argv);
  ASSERT_TRUE(server.running());
  const std::optional<std::string> port = ListeningPort(server);
  ASSERT_TRUE(port.has_value()) << server.Stderr();
  const HealthResult health =
      RunHealthCheck({"--address", "127.0.0.1:" + *port, "--tls_ca", credentials + "/clients-ca.pem", "--tls_cert",
                      credentials + "/client.pem", "--tls_key", credentials + "/client.key"});
  EXPECT_EQ(health.exit_code, 0) << health.err;
  EXPECT_EQ(health.out, "SERVING");
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

TEST(SystemdUnitTest, RunsAsADedicatedUserRestartsOnFailureAndOutwaitsTheShutdown) {
  const SystemdUnit unit = ReadUnit();
  EXPECT_FALSE(unit.Get("User").empty());
  EXPECT_NE(unit.Get("User"), "root");
  EXPECT_EQ(unit.Get("Restart"), "on-failure");
  EXPECT_EQ(unit.Get("KillSignal"), "SIGTERM");
  EXPECT_EQ(unit.Get("NoNewPrivileges"), "yes");
  EXPECT_EQ(unit.Get("ProtectSystem"), "strict");
  // The drain takes at most twice --shutdown_grace (producers, then gRPC's
  // wait for clients): systemd must not SIGKILL before.
  absl::Duration grace, stop;
  const std::vector<std::string> argv = absl::StrSplit(unit.Get("ExecStart"), ' ', absl::SkipEmpty());
  ASSERT_TRUE(absl::ParseDuration(FlagValue(argv, "--shutdown_grace"), &grace)) << "ExecStart: --shutdown_grace";
  ASSERT_TRUE(absl::ParseDuration(unit.Get("TimeoutStopSec"), &stop)) << unit.Get("TimeoutStopSec");
  EXPECT_GT(stop, 2 * grace);
}

// --- the Dockerfile --------------------------------------------------------------

// Instructions with their continuation lines joined, comments dropped.
std::vector<std::string> DockerInstructions() {
  std::vector<std::string> instructions;
  std::string current;
  for (absl::string_view line : absl::StrSplit(ReadFile(kDeployDir + "/Dockerfile"), '\n')) {
    const absl::string_view stripped = absl::StripLeadingAsciiWhitespace(line);
    if (stripped.empty() || stripped[0] == '#') continue;
    if (absl::EndsWith(line, "\\")) {
      absl::StrAppend(&current, line.substr(0, line.size() - 1), " ");
      continue;
    }
    absl::StrAppend(&current, line);
    instructions.push_back(current);
    current.clear();
  }
  return instructions;
}

// The strings of an exec-form JSON array (["a", "b"]); the Dockerfile's are
// plain, without escapes.
std::vector<std::string> ExecForm(const std::string& text) {
  std::vector<std::string> items;
  const std::regex item("\"([^\"]*)\"");
  const size_t open = text.find('[');
  if (open == std::string::npos) return items;
  const std::string array = text.substr(open);
  for (auto it = std::sregex_iterator(array.begin(), array.end(), item); it != std::sregex_iterator(); ++it) {
    items.push_back((*it)[1]);
  }
  return items;
}

TEST(DockerfileTest, HealthcheckAndEntrypointRunWhatTheImageInstalls) {
  const std::vector<std::string> instructions = DockerInstructions();
  std::vector<std::string> from, installed, healthcheck, entrypoint, user, expose;
  for (const std::string& instruction : instructions) {
    const std::string keyword = instruction.substr(0, instruction.find(' '));
    const std::string rest = instruction.substr(keyword.size());
    if (keyword == "FROM") from.push_back(std::string(absl::StripAsciiWhitespace(rest)));
    if (keyword == "HEALTHCHECK") healthcheck = ExecForm(rest);
    if (keyword == "ENTRYPOINT") entrypoint = ExecForm(rest);
    if (keyword == "USER") user.push_back(std::string(absl::StripAsciiWhitespace(rest)));
    if (keyword == "EXPOSE") expose.push_back(std::string(absl::StripAsciiWhitespace(rest)));
    // The build stage installs with `install ... SOURCE DEST`; the last
    // word before "&&" or the end is the destination.
    if (keyword == "RUN") {
      for (absl::string_view command : absl::StrSplit(rest, "&&")) {
        std::vector<std::string> words = absl::StrSplit(command, ' ', absl::SkipEmpty());
        if (!words.empty() && words[0] == "install") installed.push_back(words.back());
      }
    }
  }
  // A build stage, the clients image and the server image, last: what a
  // `docker build` without --target makes.
  ASSERT_EQ(from.size(), 3u) << "build, clients and server stages";
  EXPECT_THAT(from[0], testing::StartsWith("debian:12 AS "));
  EXPECT_EQ(from[1], "debian:12-slim AS clients");
  EXPECT_EQ(from[2], "debian:12-slim AS server");
  EXPECT_THAT(installed, testing::IsSupersetOf(
                             {kInstalledServer, kInstalledHealthCheck, kInstalledEntrypoint, kInstalledHealthScript}));
  EXPECT_THAT(healthcheck, ElementsAre(kInstalledHealthScript));
  EXPECT_THAT(entrypoint, ElementsAre(kInstalledEntrypoint));
  EXPECT_THAT(expose, ElementsAre("50051"));
  ASSERT_EQ(user.size(), 2u) << "the clients and the server run unprivileged";
  for (const std::string& u : user) {
    EXPECT_NE(u.substr(0, u.find(':')), "0");
    EXPECT_NE(u.substr(0, u.find(':')), "root");
  }
  // The build tree lays the binaries out where the install lines take them
  // from (…/server/uavtrack_server, …/client/uavtrack_health_check).
  const std::string dockerfile = ReadFile(kDeployDir + "/Dockerfile");
  EXPECT_THAT(std::string(UAVTRACK_SERVER_BIN), testing::EndsWith("/server/uavtrack_server"));
  EXPECT_THAT(dockerfile, HasSubstr("/server/uavtrack_server " + std::string(kInstalledServer)));
  EXPECT_THAT(std::string(UAVTRACK_HEALTH_CHECK_BIN), testing::EndsWith("/client/uavtrack_health_check"));
  EXPECT_THAT(dockerfile, HasSubstr("/client/uavtrack_health_check " + std::string(kInstalledHealthCheck)));
  EXPECT_THAT(dockerfile, HasSubstr("deploy/entrypoint.sh " + std::string(kInstalledEntrypoint)));
  EXPECT_THAT(dockerfile, HasSubstr("deploy/health_check.sh " + std::string(kInstalledHealthScript)));
  EXPECT_THAT(dockerfile, HasSubstr("deploy/demo.sh /opt/uavtrack-clients/deploy/demo.sh"));
  // Only a build without tests, benchmarks and tools: no PCL io, no VTK.
  EXPECT_THAT(dockerfile, HasSubstr("-DUAVTRACK_SERVICE_ONLY=ON"));
}

TEST(DockerfileTest, TheHealthcheckDialsThePortOfUavtrackAddress) {
  // The server on an ephemeral loopback port, as the entrypoint starts it.
  ChildProcess server(EntrypointCommand({"UAVTRACK_ADDRESS=127.0.0.1:0", "UAVTRACK_SHUTDOWN_GRACE=1s"}));
  ASSERT_TRUE(server.running());
  const std::optional<std::string> port = ListeningPort(server);
  ASSERT_TRUE(port.has_value()) << server.Stderr();
  // A wildcard host is dialled on loopback; another host as given; the
  // port is always UAVTRACK_ADDRESS's, not 50051.
  for (const std::string& address : {"0.0.0.0:" + *port, "127.0.0.1:" + *port, ":" + *port}) {
    const HealthResult health = RunHealthScript({"UAVTRACK_ADDRESS=" + address});
    EXPECT_EQ(health.exit_code, 0) << address << ": " << health.err;
    EXPECT_EQ(health.out, "SERVING") << address;
  }
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);

  const std::string stopped = StoppedAddress();
  ASSERT_FALSE(stopped.empty());
  const std::string stopped_port = stopped.substr(stopped.rfind(':') + 1);
  HealthResult health = RunHealthScript({"UAVTRACK_ADDRESS=0.0.0.0:" + stopped_port});
  EXPECT_EQ(health.exit_code, 1);
  EXPECT_THAT(health.err, HasSubstr("error: " + stopped));
  health = RunHealthScript({"UAVTRACK_ADDRESS=server-without-port"});
  EXPECT_EQ(health.exit_code, 1);
  EXPECT_THAT(health.err, HasSubstr("UAVTRACK_ADDRESS=server-without-port has no numeric port"));
}

// --- the manifests and the compose file ----------------------------------------------

YamlNode Manifest(const std::string& relative) {
  absl::StatusOr<std::vector<YamlNode>> documents = ParseYamlSubset(ReadFile(kDeployDir + "/" + relative));
  EXPECT_TRUE(documents.ok()) << relative << ": " << documents.status();
  EXPECT_TRUE(documents.ok() && documents->size() == 1) << relative << ": one document";
  return documents.ok() && !documents->empty() ? (*documents)[0] : YamlNode{};
}

TEST(ManifestTest, EveryFileIsYaml) {
  std::vector<std::string> files = {"docker-compose.yml"};
  for (const auto& entry : std::filesystem::directory_iterator(kDeployDir + "/k8s")) {
    files.push_back("k8s/" + entry.path().filename().string());
  }
  EXPECT_GE(files.size(), 6u);
  for (const std::string& file : files) {
    absl::StatusOr<std::vector<YamlNode>> documents = ParseYamlSubset(ReadFile(kDeployDir + "/" + file));
    ASSERT_TRUE(documents.ok()) << file << ": " << documents.status();
    ASSERT_FALSE(documents->empty()) << file;
    if (absl::StartsWith(file, "k8s/")) {
      for (const YamlNode& document : *documents) {
        EXPECT_FALSE(document.ScalarAt("apiVersion").empty()) << file;
        EXPECT_FALSE(document.ScalarAt("kind").empty()) << file;
        EXPECT_FALSE(document.ScalarAt("metadata.name").empty()) << file;
      }
    }
  }
}

TEST(ManifestTest, TheSubsetReaderRejectsWhatItDoesNotUnderstand) {
  EXPECT_TRUE(ParseYamlSubset("a:\n  b: 1\n  c:\n    - x\n    - y: 2\n      z: 3\n").ok());
  EXPECT_FALSE(ParseYamlSubset("a: 1\na: 2\n").ok());            // a key twice
  EXPECT_FALSE(ParseYamlSubset("a:\n  b: 1\n   c: 2\n").ok());     // bad indentation
  EXPECT_FALSE(ParseYamlSubset("a:\n\tb: 1\n").ok());            // a tab
  EXPECT_FALSE(ParseYamlSubset("a: {b: 1}\n").ok());             // flow style
  EXPECT_FALSE(ParseYamlSubset("a: b: c\n").ok());               // ": " in a plain scalar
  EXPECT_FALSE(ParseYamlSubset("a: \"open\n").ok());             // a quote left open
  EXPECT_FALSE(ParseYamlSubset("a:\n  - x\n  b: 1\n").ok());     // a key among items
  absl::StatusOr<std::vector<YamlNode>> block = ParseYamlSubset("a: |\n  # kept\n  x: 1\nb: 'it''s'  # gone\n");
  ASSERT_TRUE(block.ok()) << block.status();
  EXPECT_EQ((*block)[0].ScalarAt("a"), "# kept\nx: 1\n");
  EXPECT_EQ((*block)[0].ScalarAt("b"), "it's");
}

// The app.kubernetes.io/name label (a key with dots: not for At()).
std::string AppLabel(const YamlNode* labels) {
  const YamlNode* name = labels == nullptr ? nullptr : labels->Get("app.kubernetes.io/name");
  return name == nullptr ? "" : name->scalar;
}

// The container's named ports, and checks of its probes: gRPC on 50051.
void ExpectServerContainer(const YamlNode& pod_spec, const std::string& file, std::vector<std::string>* services) {
  const YamlNode* container = pod_spec.At("containers.0");
  ASSERT_NE(container, nullptr) << file;
  EXPECT_EQ(container->ScalarAt("ports.0.name"), "grpc") << file;
  EXPECT_EQ(container->ScalarAt("ports.0.containerPort"), "50051") << file;
  for (const std::string probe : {"livenessProbe", "readinessProbe"}) {
    EXPECT_EQ(container->ScalarAt(probe + ".grpc.port"), "50051") << file << " " << probe;
    services->push_back(container->ScalarAt(probe + ".grpc.service"));
  }
  for (const std::string resource : {"requests.cpu", "requests.memory", "limits.cpu", "limits.memory"}) {
    EXPECT_FALSE(container->ScalarAt("resources." + resource).empty()) << file << " " << resource;
  }
  EXPECT_EQ(container->ScalarAt("securityContext.allowPrivilegeEscalation"), "false") << file;
  EXPECT_EQ(pod_spec.ScalarAt("securityContext.runAsNonRoot"), "true") << file;
  // The server's shutdown must fit in the pod's grace period.
  std::string grace;
  if (const YamlNode* env = container->Get("env")) {
    for (const YamlNode& variable : env->seq) {
      if (variable.ScalarAt("name") == "UAVTRACK_SHUTDOWN_GRACE") grace = variable.ScalarAt("value");
    }
  }
  absl::Duration server_grace;
  int pod_grace = 0;
  ASSERT_TRUE(absl::ParseDuration(grace, &server_grace)) << file << ": UAVTRACK_SHUTDOWN_GRACE";
  ASSERT_TRUE(absl::SimpleAtoi(pod_spec.ScalarAt("terminationGracePeriodSeconds"), &pod_grace)) << file;
  EXPECT_GT(absl::Seconds(pod_grace), 2 * server_grace) << file;
}

// Every service the probes ask about answers SERVING from the real server.
void ExpectServed(const std::vector<std::string>& services) {
  ChildProcess server({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  ASSERT_TRUE(server.running());
  const std::optional<std::string> port = ListeningPort(server);
  ASSERT_TRUE(port.has_value()) << server.Stderr();
  for (const std::string& service : services) {
    const HealthResult health = RunHealthCheck({"--address", "127.0.0.1:" + *port, "--service", service});
    EXPECT_EQ(health.out, "SERVING") << "service \"" << service << "\": " << health.err;
  }
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

TEST(ManifestTest, DeploymentProbesAndServiceNameTheServersPortAndHealthServices) {
  const YamlNode deployment = Manifest("k8s/deployment.yaml");
  const YamlNode service = Manifest("k8s/service.yaml");
  const YamlNode configmap = Manifest("k8s/configmap.yaml");
  EXPECT_EQ(deployment.ScalarAt("kind"), "Deployment");
  EXPECT_EQ(deployment.ScalarAt("spec.replicas"), "1");
  const std::string pod_label = AppLabel(deployment.At("spec.template.metadata.labels"));
  ASSERT_FALSE(pod_label.empty());
  EXPECT_EQ(AppLabel(deployment.At("spec.selector.matchLabels")), pod_label);
  std::vector<std::string> probed;
  const YamlNode* pod_spec = deployment.At("spec.template.spec");
  ASSERT_NE(pod_spec, nullptr);
  ExpectServerContainer(*pod_spec, "deployment.yaml", &probed);
  EXPECT_EQ(pod_spec->ScalarAt("volumes.0.configMap.name"), configmap.ScalarAt("metadata.name"));

  EXPECT_EQ(service.ScalarAt("kind"), "Service");
  EXPECT_EQ(AppLabel(service.At("spec.selector")), pod_label);
  EXPECT_EQ(service.ScalarAt("spec.ports.0.port"), "50051");
  EXPECT_EQ(service.ScalarAt("spec.ports.0.targetPort"), "grpc");  // the container's named port
  ExpectServed(probed);
}

TEST(ManifestTest, StatefulSetReplicasAdvertiseTheirOwnHeadlessServiceNames) {
  const YamlNode statefulset = Manifest("k8s/statefulset.yaml");
  const YamlNode headless = Manifest("k8s/headless-service.yaml");
  EXPECT_EQ(statefulset.ScalarAt("kind"), "StatefulSet");
  EXPECT_EQ(headless.ScalarAt("kind"), "Service");
  EXPECT_EQ(headless.ScalarAt("spec.clusterIP"), "None");
  const std::string service_name = headless.ScalarAt("metadata.name");
  EXPECT_EQ(statefulset.ScalarAt("spec.serviceName"), service_name);
  const std::string pod_label = AppLabel(statefulset.At("spec.template.metadata.labels"));
  ASSERT_FALSE(pod_label.empty());
  EXPECT_EQ(AppLabel(statefulset.At("spec.selector.matchLabels")), pod_label);
  EXPECT_EQ(AppLabel(headless.At("spec.selector")), pod_label);
  EXPECT_EQ(headless.ScalarAt("spec.ports.0.port"), "50051");
  EXPECT_EQ(headless.ScalarAt("spec.ports.0.targetPort"), "grpc");

  const YamlNode* pod_spec = statefulset.At("spec.template.spec");
  ASSERT_NE(pod_spec, nullptr);
  std::vector<std::string> probed;
  ExpectServerContainer(*pod_spec, "statefulset.yaml", &probed);
  // Kubernetes expands $(VAR) only from variables listed before.
  const YamlNode* env = pod_spec->At("containers.0.env");
  ASSERT_NE(env, nullptr);
  std::vector<std::string> defined;
  std::string advertised;
  for (const YamlNode& variable : env->seq) {
    const std::string name = variable.ScalarAt("name");
    if (name == "POD_NAME") {
      EXPECT_EQ(variable.ScalarAt("valueFrom.fieldRef.fieldPath"), "metadata.name");
    }
    if (name == "POD_NAMESPACE") {
      EXPECT_EQ(variable.ScalarAt("valueFrom.fieldRef.fieldPath"), "metadata.namespace");
    }
    if (name == "UAVTRACK_ADVERTISE_ADDRESS") {
      advertised = variable.ScalarAt("value");
      EXPECT_THAT(defined, testing::IsSupersetOf({"POD_NAME", "POD_NAMESPACE"}));
    }
    defined.push_back(name);
  }
  EXPECT_EQ(advertised, "$(POD_NAME)." + service_name + ".$(POD_NAMESPACE).svc.cluster.local:50051");
  ExpectServed(probed);
}

TEST(ManifestTest, ConfigMapHoldsADetectorAndATrackerConfigThatLoad) {
  const YamlNode configmap = Manifest("k8s/configmap.yaml");
  EXPECT_EQ(configmap.ScalarAt("kind"), "ConfigMap");
  const YamlNode* data = configmap.Get("data");
  ASSERT_NE(data, nullptr);
  const std::string dir = ::testing::TempDir() + "/configmap";
  std::filesystem::create_directories(dir);
  // As mounted: one file per key; the clients load them with
  // --detector_config / --tracker_config.
  ASSERT_NE(data->Get("detector.textproto"), nullptr);
  ASSERT_NE(data->Get("tracker.textproto"), nullptr);
  std::ofstream(dir + "/detector.textproto") << data->Get("detector.textproto")->scalar;
  std::ofstream(dir + "/tracker.textproto") << data->Get("tracker.textproto")->scalar;
  absl::StatusOr<v1::DetectorConfig> detector = config::LoadDetectorConfig(dir + "/detector.textproto");
  ASSERT_TRUE(detector.ok()) << detector.status();
  EXPECT_EQ(detector->preset(), "S1");
  absl::StatusOr<v1::TrackerConfig> tracker = config::LoadTrackerConfig(dir + "/tracker.textproto");
  ASSERT_TRUE(tracker.ok()) << tracker.status();
  EXPECT_EQ(tracker->association(), v1::ASSOCIATION_JPDA);
}

TEST(ManifestTest, ComposeRunsTheServerAndADemoThatEndsByItself) {
  const YamlNode compose = Manifest("docker-compose.yml");
  // Debian's docker-compose 1.29 refuses a top-level name.
  EXPECT_EQ(compose.Get("name"), nullptr);
  const YamlNode* services = compose.Get("services");
  ASSERT_NE(services, nullptr);
  ASSERT_NE(services->Get("server"), nullptr);
  const YamlNode& server = *services->Get("server");
  EXPECT_EQ(server.ScalarAt("ports.0"), "50051:50051");
  // The metrics: served on every interface of the container, published on
  // the host's loopback, dialled by the demo at the server's compose name.
  EXPECT_EQ(server.ScalarAt("environment.UAVTRACK_METRICS_ADDRESS"), "0.0.0.0:9464");
  EXPECT_EQ(server.ScalarAt("ports.1"), "127.0.0.1:9464:9464");
  EXPECT_EQ(server.ScalarAt("build.dockerfile"), "deploy/Dockerfile");
  EXPECT_EQ(server.ScalarAt("build.target"), "server");
  EXPECT_EQ(server.ScalarAt("read_only"), "true");
  EXPECT_EQ(server.ScalarAt("cap_drop.0"), "ALL");
  EXPECT_EQ(server.ScalarAt("environment.UAVTRACK_ADVERTISE_ADDRESS"), "server:50051");
  const YamlNode* test = server.At("healthcheck.test");
  ASSERT_NE(test, nullptr);
  ASSERT_GE(test->seq.size(), 2u);
  EXPECT_EQ(test->seq[0].scalar, "CMD");
  EXPECT_EQ(test->seq[1].scalar, kInstalledHealthScript);

  // The demo: the clients image, once the server is healthy, running
  // demo.sh against the server's compose name; only with --profile demo.
  ASSERT_NE(services->Get("demo"), nullptr);
  const YamlNode& demo = *services->Get("demo");
  EXPECT_EQ(demo.ScalarAt("profiles.0"), "demo");
  EXPECT_EQ(demo.ScalarAt("build.target"), "clients");
  EXPECT_EQ(demo.ScalarAt("depends_on.server.condition"), "service_healthy");
  EXPECT_EQ(demo.ScalarAt("entrypoint.0"), kInstalledDemo);
  EXPECT_EQ(demo.ScalarAt("command.0"), "server:50051");
  EXPECT_EQ(demo.ScalarAt("command.2"), "/shared");
  EXPECT_EQ(demo.ScalarAt("environment.UAVTRACK_SERVER_METRICS"), "server:9464");
  EXPECT_EQ(demo.ScalarAt("volumes.1"), "shared:/shared");
  ASSERT_NE(compose.At("volumes.shared"), nullptr);

  // The healthcheck's command line passes against the real server, with
  // the compose file's UAVTRACK_ADDRESS moved to the test's port.
  ChildProcess real({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  ASSERT_TRUE(real.running());
  const std::optional<std::string> port = ListeningPort(real);
  ASSERT_TRUE(port.has_value()) << real.Stderr();
  const std::string address = server.ScalarAt("environment.UAVTRACK_ADDRESS");
  EXPECT_EQ(address, "0.0.0.0:50051");
  const std::vector<std::string> environment = {absl::StrCat("UAVTRACK_HEALTH_CHECK_BIN=", UAVTRACK_HEALTH_CHECK_BIN),
                                                "UAVTRACK_ADDRESS=0.0.0.0:" + *port};
  std::vector<std::string> argv = {"/usr/bin/env", "-i", "PATH=/usr/bin:/bin"};
  argv.insert(argv.end(), environment.begin(), environment.end());
  argv.push_back(kDeployDir + "/health_check.sh");
  for (size_t i = 2; i < test->seq.size(); ++i) argv.push_back(test->seq[i].scalar);
  ChildProcess check(argv);
  ASSERT_TRUE(check.running());
  EXPECT_EQ(check.ReadLine().value_or(""), "SERVING");
  EXPECT_EQ(check.Wait(), 0) << check.Stderr();
  real.Signal(SIGTERM);
  EXPECT_EQ(real.Wait(), 0);
}

}  // namespace
}  // namespace uavtrack
