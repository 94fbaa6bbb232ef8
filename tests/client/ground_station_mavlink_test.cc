// uavtrack_ground_station --mavlink as separate processes on the loopback:
// the server, the station, a replay of the fixture log, and node-mavlink
// (tests/client/mavlink_listener.cjs) in the place of the ground control
// station. What node-mavlink decoded is checked against the station's CSV
// with PROJ for the geodesy (tests/client/mavlink_csv_check.py): every
// confirmed row sent, once, in order, with its position, velocity, course and
// identity; valid checksums; HEARTBEATs.
#include <arpa/inet.h>

#include <csignal>
#include <optional>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/livox/udp_socket.h"
#include "tests/testing/child_process.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;

constexpr char kOrigin[] = "47.397742,8.545594,488.0";
constexpr char kNodeEnvironment[] = ". tests/fixtures/npm_env.sh";

// The number after `prefix` on a child's first line ("listening on port N"
// of the server and of the listener); empty when the line is another.
std::string PortAfter(testing_util::ChildProcess& child, absl::string_view prefix) {
  const std::optional<std::string> line = child.ReadLine();
  if (!line.has_value() || !absl::StartsWith(*line, prefix)) return "";
  const std::string rest = line->substr(prefix.size());
  return rest.substr(0, rest.find(','));
}

// Ends the listener: the datagram it waits for, sent after everything the
// station sent (which is in the listener's socket once the station exited).
void EndListener(const std::string& port) {
  absl::StatusOr<livox::UdpSocket> socket = livox::UdpSocket::Bind("127.0.0.1:0");
  ASSERT_TRUE(socket.ok()) << socket.status();
  absl::StatusOr<sockaddr_in> to = livox::ParseHostPort("127.0.0.1:" + port);
  ASSERT_TRUE(to.ok()) << to.status();
  constexpr absl::string_view kEnd = "uavtrack: end";
  ASSERT_TRUE(
      socket->SendTo(absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(kEnd.data()), kEnd.size()), *to).ok());
}

TEST(GroundStationMavlinkTest, NodeMavlinkDecodesEveryConfirmedRowOfTheCsv) {
  const std::string dir = testing_util::MakeTempDir();
  // node-mavlink into its cache first: the first run on a machine downloads it.
  const testing_util::CommandResult npm = testing_util::RunCommand(absl::StrCat("bash -c '", kNodeEnvironment, "'"));
  ASSERT_EQ(npm.exit_code, 0) << npm.output;
  testing_util::ChildProcess listener(
      {"/bin/bash", "-c",
       absl::StrCat(kNodeEnvironment, " && exec node tests/client/mavlink_listener.cjs ", dir, "/mavlink.jsonl")});
  const std::string listener_port = PortAfter(listener, "listening on port ");
  ASSERT_FALSE(listener_port.empty()) << listener.Stderr();

  testing_util::ChildProcess server({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  const std::string address = "127.0.0.1:" + PortAfter(server, "listening on port ");
  const std::string ticket = dir + "/ticket";
  const testing_util::CommandResult created =
      testing_util::RunCommand(absl::StrCat(UAVTRACK_SESSION_BIN, " --server ", address, " --create ", ticket));
  ASSERT_EQ(created.exit_code, 0) << created.output;

  testing_util::ChildProcess station({UAVTRACK_GROUND_STATION_BIN, "--server=" + address, "--ticket=" + ticket,
                                      "--table=off", "--csv=" + dir + "/station.csv",
                                      "--mavlink=udp:127.0.0.1:" + listener_port, std::string("--origin=") + kOrigin});
  const std::optional<std::string> subscribed = station.ReadLine();
  ASSERT_TRUE(subscribed.has_value()) << station.Stderr();
  // The first HEARTBEAT (the station's first clock tick) before any frame.
  EXPECT_EQ(listener.ReadLine(), std::optional<std::string>("heartbeat")) << listener.Stderr();

  const testing_util::CommandResult replayed =
      testing_util::RunCommand(absl::StrCat(UAVTRACK_REPLAY_BIN, " --server ", address, " --ticket ", ticket,
                                            " --log tests/fixtures/ros/source_log", " --speed 0"));
  ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
  const testing_util::CommandResult closed =
      testing_util::RunCommand(absl::StrCat(UAVTRACK_SESSION_BIN, " --server ", address, " --close ", ticket));
  ASSERT_EQ(closed.exit_code, 0) << closed.output;
  ASSERT_EQ(station.Wait(), 0) << station.Stderr();
  EXPECT_EQ(station.Stderr().find("error"), std::string::npos) << station.Stderr();

  EndListener(listener_port);
  ASSERT_EQ(listener.Wait(), 0) << listener.Stderr();
  const testing_util::CommandResult checked = testing_util::RunCommand(
      absl::StrCat("/usr/bin/python3 tests/client/mavlink_csv_check.py --jsonl ", dir, "/mavlink.jsonl --csv ", dir,
                   "/station.csv --ticket ", ticket, " --origin ", kOrigin, " --system_id 1 --component_id 156"));
  EXPECT_EQ(checked.exit_code, 0) << checked.output;
  EXPECT_THAT(checked.output, HasSubstr("ok: "));
  std::printf("%s", checked.output.c_str());

  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

TEST(GroundStationMavlinkTest, ABadFlagEndsTheStationNamingIt) {
  const std::string station = absl::StrCat(UAVTRACK_GROUND_STATION_BIN, " --ticket=/nonexistent --table=off ");
  const testing_util::CommandResult scheme =
      testing_util::RunCommand(station + "--mavlink=tcp:127.0.0.1:14550 --origin=" + kOrigin);
  EXPECT_EQ(scheme.exit_code, 1);
  EXPECT_THAT(scheme.output, HasSubstr("--mavlink: 'tcp:127.0.0.1:14550'"));
  const testing_util::CommandResult no_origin = testing_util::RunCommand(station + "--mavlink=udp:127.0.0.1:14550");
  EXPECT_EQ(no_origin.exit_code, 1);
  EXPECT_THAT(no_origin.output, HasSubstr("--mavlink needs --origin"));
  const testing_util::CommandResult alone = testing_util::RunCommand(station + "--origin=" + kOrigin);
  EXPECT_EQ(alone.exit_code, 1);
  EXPECT_THAT(alone.output, HasSubstr("--origin"));
  const testing_util::CommandResult help = testing_util::RunCommand(station + "--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("--mavlink_system_id"));
  EXPECT_THAT(help.output, HasSubstr("MAV_COMP_ID_ADSB"));
}

}  // namespace
}  // namespace uavtrack
