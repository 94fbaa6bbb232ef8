// The clients stopped part-way, as separate processes on loopback with the
// real server: a replay interrupted by SIGINT or SIGTERM keeps what it got
// and closes only the session it created; a ground station killed with
// SIGKILL leaves track files that read back, holding every frame it wrote.
// The moment to stop comes from the service itself (frames seen by a
// subscriber of the session, rows in the station's JSON lines), never from
// a timer.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/scan_source.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/client/service_client.h"
#include "lib/io/track_file.h"
#include "lib/sim/scenario_log.h"
#include "lib/sim/scenario_presets.h"
#include "lib/wire/frame_codec.h"
#include "tests/testing/child_process.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack {
namespace interruption_test {
namespace {

using ::testing::HasSubstr;
using testing_util::ChildProcess;
using testing_util::RunCommand;

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A server on an ephemeral loopback port and a simulated log of 60 scans
// (6 s) in which the S1 detector finds targets from the first scans.
class InterruptionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_util::MakeTempDir();
    sim::PresetOptions preset;
    preset.num_scans = 60;
    auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc4-moderate", preset), 1);
    ASSERT_TRUE(scenario.ok());
    ASSERT_TRUE(sim::RecordScenario(*scenario, log(), /*overwrite=*/true).ok());
    server_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
    const std::optional<std::string> line = server_->ReadLine();
    ASSERT_TRUE(line.has_value() && absl::StartsWith(*line, "listening on port "));
    const std::string port = line->substr(std::string("listening on port ").size());
    address_ = "127.0.0.1:" + port.substr(0, port.find(','));
    stub_ = v1::PerceptionService::NewStub(grpc::CreateChannel(address_, grpc::InsecureChannelCredentials()));
  }
  void TearDown() override {
    if (server_ == nullptr) return;
    server_->Signal(SIGTERM);
    EXPECT_EQ(server_->Wait(), 0);
  }

  std::string log() const { return dir_ + "/log"; }
  std::string session_list() const {
    return RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + address_ + " --list").output;
  }
  // A subscription to the ticket's session that misses no frame from now
  // on (the server's initial metadata has come).
  std::unique_ptr<grpc::ClientReader<v1::TrackFrame>> Subscribe(grpc::ClientContext& context,
                                                                const client::SessionTicket& ticket) {
    client::Authorize(context, ticket);
    v1::SessionRef ref;
    ref.set_session_id(ticket.session_id);
    std::unique_ptr<grpc::ClientReader<v1::TrackFrame>> reader = stub_->SubscribeTracks(&context, ref);
    reader->WaitForInitialMetadata();
    return reader;
  }

  std::string dir_;
  std::string address_;
  std::unique_ptr<ChildProcess> server_;
  std::unique_ptr<v1::PerceptionService::Stub> stub_;
};

// "interrupted (SIGINT) after N of 60 scans sent to session S: F frames,
// R track rows; session closed": N and F.
std::pair<size_t, size_t> SentAndFrames(const std::string& summary) {
  const std::vector<std::string> words = absl::StrSplit(summary, ' ');
  size_t sent = 0, frames = 0;
  for (size_t i = 0; i + 1 < words.size(); ++i) {
    if (words[i] == "after") {
      EXPECT_TRUE(absl::SimpleAtoi(words[i + 1], &sent)) << summary;
    }
    if (words[i + 1] == "frames,") {
      EXPECT_TRUE(absl::SimpleAtoi(words[i], &frames)) << summary;
    }
  }
  return {sent, frames};
}

TEST_F(InterruptionTest, ReplayInterruptedBySigintWritesWhatItGotAndClosesItsSession) {
  ChildProcess replay({UAVTRACK_REPLAY_BIN, "--server=" + address_, "--log=" + log(), "--speed=1", "--preset=S1",
                       "--ticket_out=" + dir_ + "/ticket", "--tracks_out=" + dir_ + "/replay.csv"});
  const std::optional<std::string> streaming = replay.ReadLine();
  ASSERT_TRUE(streaming.has_value()) << replay.Stderr();
  ASSERT_THAT(*streaming, HasSubstr("streaming 60 scans to session"));
  // The ticket is written before the stream opens.
  absl::StatusOr<client::SessionTicket> ticket = client::ReadTicket(dir_ + "/ticket");
  ASSERT_TRUE(ticket.ok()) << ticket.status();
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReader<v1::TrackFrame>> frames = Subscribe(context, *ticket);
  v1::TrackFrame frame;
  for (int seen = 0; seen < 10; ++seen) ASSERT_TRUE(frames->Read(&frame));
  replay.Signal(SIGINT);  // mid-replay: 10 of 60 scans answered at the recorded pace
  int64_t last_t_ns = frame.t_ns();
  while (frames->Read(&frame)) last_t_ns = frame.t_ns();  // until the replay closes the session

  EXPECT_EQ(replay.Wait(), 130) << replay.Stderr();
  const std::optional<std::string> summary = replay.ReadLine();
  ASSERT_TRUE(summary.has_value());
  EXPECT_THAT(*summary, HasSubstr("interrupted (SIGINT) after"));
  EXPECT_THAT(*summary, HasSubstr("session closed"));
  const auto [sent, answered] = SentAndFrames(*summary);
  EXPECT_GE(sent, 10u);
  EXPECT_LT(sent, 60u);
  EXPECT_EQ(answered, sent) << "the frames of every scan sent are collected";
  absl::StatusOr<std::unique_ptr<client::ScanSource>> source = client::OpenRecordedLog(log());
  ASSERT_TRUE(source.ok());
  EXPECT_EQ(last_t_ns, (*source)->TimeNs(sent - 1)) << "the subscriber saw the frame of the last scan sent";

  // The CSV holds the rows of exactly the scans sent: uavtrack_track's rows
  // of the same log up to the last of them.
  ASSERT_TRUE(io::ReadTrackFile(dir_ + "/replay.csv").ok());
  const auto tracked =
      RunCommand(std::string(UAVTRACK_TRACK_BIN) + " --log " + log() + " --preset S1 --out " + dir_ + "/track.csv");
  ASSERT_EQ(tracked.exit_code, 0) << tracked.output;
  absl::StatusOr<std::vector<TrackEstimate>> all = io::ReadTrackFile(dir_ + "/track.csv");
  ASSERT_TRUE(all.ok());
  std::vector<std::string> want = {io::kTrackHeader};
  for (const TrackEstimate& t : *all) {
    if (t.t_ns <= (*source)->TimeNs(sent - 1)) want.push_back(io::FormatTrackRow(t));
  }
  EXPECT_GT(want.size(), 10u) << "rows were compared";
  EXPECT_EQ(Lines(dir_ + "/replay.csv"), want);
  EXPECT_THAT(session_list(), HasSubstr("no sessions on " + address_));
}

TEST_F(InterruptionTest, ReplayInterruptedBySigtermLeavesTheSessionOfItsTicketOpen) {
  const std::string ticket_path = dir_ + "/ticket";
  const auto created = RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + address_ + " --create " +
                                  ticket_path + " --preset S1");
  ASSERT_EQ(created.exit_code, 0) << created.output;
  absl::StatusOr<client::SessionTicket> ticket = client::ReadTicket(ticket_path);
  ASSERT_TRUE(ticket.ok());
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReader<v1::TrackFrame>> frames = Subscribe(context, *ticket);
  ChildProcess replay({UAVTRACK_REPLAY_BIN, "--server=" + address_, "--ticket=" + ticket_path, "--log=" + log(),
                       "--speed=1", "--tracks_out=" + dir_ + "/replay.csv"});
  v1::TrackFrame frame;
  for (int seen = 0; seen < 5; ++seen) ASSERT_TRUE(frames->Read(&frame));
  replay.Signal(SIGTERM);
  EXPECT_EQ(replay.Wait(), 130) << replay.Stderr();
  ASSERT_TRUE(replay.ReadLine().has_value());  // "streaming ..."
  const std::optional<std::string> summary = replay.ReadLine();
  ASSERT_TRUE(summary.has_value());
  EXPECT_THAT(*summary, HasSubstr("interrupted (SIGTERM)"));
  EXPECT_THAT(*summary, HasSubstr("session left open"));
  EXPECT_TRUE(io::ReadTrackFile(dir_ + "/replay.csv").ok());
  EXPECT_THAT(session_list(), HasSubstr(ticket->session_id));
  context.TryCancel();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A loopback TCP port that accepts connections and never says a word: a
// server that hangs.
class SilentListener {
 public:
  SilentListener() : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t size = sizeof address;
    if (bind(fd_, reinterpret_cast<sockaddr*>(&address), size) != 0 || listen(fd_, 4) != 0 ||
        getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &size) != 0) {
      ADD_FAILURE() << "no loopback listener";
    }
    port_ = ntohs(address.sin_port);
  }
  ~SilentListener() {
    if (accepted_ >= 0) close(accepted_);
    close(fd_);
  }
  int port() const { return port_; }
  // Waits (up to 30 s, against a hung child) for a connection.
  bool Accept() {
    pollfd ready{fd_, POLLIN, 0};
    if (poll(&ready, 1, 30'000) != 1) return false;
    accepted_ = accept(fd_, nullptr, nullptr);
    return accepted_ >= 0;
  }

 private:
  const int fd_;
  int accepted_ = -1;
  int port_ = 0;
};

// The first signal waits for the call in flight (here one that would hang
// until gRPC gives up on the connection and the replay exits 1); a second
// one ends the replay at once.
TEST_F(InterruptionTest, ASecondSignalEndsAReplayWaitingOnAServerThatNeverAnswers) {
  SilentListener silent;
  ChildProcess replay({UAVTRACK_REPLAY_BIN, "--server=127.0.0.1:" + std::to_string(silent.port()), "--log=" + log()});
  ASSERT_TRUE(silent.Accept());  // the replay is past its start: the signals are its own
  replay.Signal(SIGINT);
  replay.Signal(SIGTERM);  // not a second SIGINT: two pending SIGINTs are one
  const int exit_code = replay.Wait();
  EXPECT_TRUE(exit_code == 128 + SIGINT || exit_code == 128 + SIGTERM) << exit_code << " " << replay.Stderr();
}

// The rows of the station's JSON lines as "t_ns,track_id" with their frame
// time, each line checked whole; what follows the last newline is a line
// still being written, left out.
std::vector<std::pair<int64_t, std::string>> JsonlRows(const std::string& path) {
  std::vector<std::string> lines = absl::StrSplit(Slurp(path), '\n');
  lines.pop_back();
  std::vector<std::pair<int64_t, std::string>> rows;
  for (const std::string& line : lines) {
    EXPECT_TRUE(absl::StartsWith(line, "{\"session\":") && absl::EndsWith(line, "]}")) << line;
    const size_t t = line.find("\"t_ns\":") + 7;
    const size_t id = line.find("\"track_id\":") + 11;
    int64_t t_ns = 0;
    EXPECT_TRUE(absl::SimpleAtoi(line.substr(t, line.find(',', t) - t), &t_ns)) << line;
    rows.emplace_back(t_ns, absl::StrCat(t_ns, ",", line.substr(id, line.find(',', id) - id)));
  }
  return rows;
}

size_t DistinctTimes(const std::vector<std::pair<int64_t, std::string>>& rows) {
  std::set<int64_t> times;
  for (const auto& [t, row] : rows) times.insert(t);
  return times.size();
}

TEST_F(InterruptionTest, GroundStationKilledMidReplayLeavesFilesWithEveryFrameItWrote) {
  const std::string ticket_path = dir_ + "/ticket";
  ASSERT_EQ(RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + address_ + " --create " + ticket_path +
                       " --preset S1")
                .exit_code,
            0);
  absl::StatusOr<client::SessionTicket> ticket = client::ReadTicket(ticket_path);
  ASSERT_TRUE(ticket.ok());
  ChildProcess station({UAVTRACK_GROUND_STATION_BIN, "--server=" + address_, "--ticket=" + ticket_path, "--table=off",
                        "--csv=" + dir_ + "/station.csv", "--jsonl=" + dir_ + "/station.jsonl"});
  ASSERT_TRUE(station.ReadLine().has_value()) << station.Stderr();  // subscribed
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReader<v1::TrackFrame>> frames = Subscribe(context, *ticket);
  ChildProcess replay({UAVTRACK_REPLAY_BIN, "--server=" + address_, "--ticket=" + ticket_path, "--log=" + log(),
                       "--speed=2", "--tracks_out=" + dir_ + "/replay.csv"});
  // Looked at once per frame of the session: killed once the station has
  // written frames with tracks for 15 instants, mid-replay.
  v1::TrackFrame frame;
  while (DistinctTimes(JsonlRows(dir_ + "/station.jsonl")) < 15) ASSERT_TRUE(frames->Read(&frame));
  station.Signal(SIGKILL);
  EXPECT_EQ(station.Wait(), -1);
  EXPECT_EQ(replay.Wait(), 0) << replay.Stderr();  // the replay goes on without the station
  ASSERT_EQ(
      testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + address_ + " --close " + ticket_path)
          .exit_code,
      0);

  // The station's CSV reads back, and is the replay's, cut after some frame.
  absl::StatusOr<std::vector<TrackEstimate>> written = io::ReadTrackFile(dir_ + "/station.csv");
  ASSERT_TRUE(written.ok()) << written.status();
  const std::vector<std::string> station_csv = Lines(dir_ + "/station.csv");
  const std::vector<std::string> replay_csv = Lines(dir_ + "/replay.csv");
  ASSERT_LE(station_csv.size(), replay_csv.size());
  EXPECT_LT(station_csv.size(), replay_csv.size()) << "killed before the end";
  EXPECT_TRUE(std::equal(station_csv.begin(), station_csv.end(), replay_csv.begin()));
  // The JSON lines end with a whole line; every row of their frames is in
  // the CSV, but for the last
  // frame's (the kill may fall between the two files' writes of a frame).
  EXPECT_TRUE(absl::EndsWith(Slurp(dir_ + "/station.jsonl"), "\n"));
  const std::vector<std::pair<int64_t, std::string>> announced = JsonlRows(dir_ + "/station.jsonl");
  std::set<std::string> in_csv;
  for (const TrackEstimate& t : *written) in_csv.insert(absl::StrCat(t.t_ns, ",", t.track_id));
  size_t checked = 0;
  for (const auto& [t_ns, row] : announced) {
    if (t_ns == announced.back().first) break;
    EXPECT_EQ(in_csv.count(row), 1u) << row;
    ++checked;
  }
  EXPECT_GT(checked, 20u);
}

}  // namespace
}  // namespace interruption_test
}  // namespace uavtrack
