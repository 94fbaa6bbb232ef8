#include "client/station/track_table.h"

#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/wire/frame_codec.h"

namespace uavtrack::client::track_table_test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kSession[] = "s1-3ab7d81c@127.0.0.1:42403";
const absl::Time kArrived = absl::FromUnixSeconds(1'700'000'000);

// A frame at `t_ns` of the sensor at the origin with the tracks `positions`
// (ids 1, 2, ...), every one moving at (-1.5, 2, -0.25) m/s.
v1::TrackFrame FrameAt(int64_t t_ns, const std::vector<Eigen::Vector3d>& positions) {
  PerceptionFrame frame;
  frame.t_ns = t_ns;
  for (size_t i = 0; i < positions.size(); ++i) {
    TrackEstimate t;
    t.track_id = static_cast<int64_t>(i) + 1;
    t.t_ns = t_ns;
    t.status = i % 2 == 0 ? TrackStatus::kConfirmed : TrackStatus::kTentative;
    t.position = positions[i];
    t.velocity = Eigen::Vector3d(-1.5, 2.0, -0.25);
    frame.tracks.push_back(t);
  }
  return wire::EncodeFrame(frame);
}

struct Token {
  std::string text;
  size_t begin, end;
};

// The words of a line with where each begins and ends.
std::vector<Token> Tokens(const std::string& line) {
  std::vector<Token> tokens;
  for (size_t i = 0; i < line.size();) {
    if (line[i] == ' ') {
      ++i;
      continue;
    }
    const size_t end = std::min(line.find(' ', i), line.size());
    tokens.push_back({line.substr(i, end - i), i, end});
    i = end;
  }
  return tokens;
}

std::vector<std::string> Words(const std::string& line) {
  std::vector<std::string> words;
  for (const Token& t : Tokens(line)) words.push_back(t.text);
  return words;
}

class TrackTableTest : public ::testing::Test {
 protected:
  TrackTableTest() {
    board_.Update(kSession, FrameAt(1'000'000'000, {{3.0, 4.0, 12.0}}));
    board_.Update(kSession, FrameAt(3'500'000'000, {{3.0, 4.0, 12.0}, {-123.4, 56.78, -9.5}}));
    sessions_[kSession].last_frame = kArrived;
  }
  std::vector<std::string> Lines(int columns, absl::Duration since = absl::Milliseconds(400),
                                 std::vector<std::string> messages = {}) {
    return TableLines(board_, sessions_, messages, kArrived + since, TableScreen{columns, 0});
  }
  TrackBoard board_;
  std::map<std::string, SessionLiveness> sessions_;
};

TEST_F(TrackTableTest, TheWholeTableFitsEightyColumnsWithItsHeaderOverItsValues) {
  const std::vector<std::string> lines = Lines(80);
  ASSERT_EQ(lines.size(), 4u);  // header, two tracks, the status line
  EXPECT_THAT(Words(lines[0]),
              ElementsAre("session", "id", "status", "x", "y", "z", "vx", "vy", "vz", "speed", "range", "age"));
  // Track 1: 5 m east-north of the sensor at 12 m up (range 13), seen 2.5 s.
  EXPECT_THAT(Words(lines[1]), ElementsAre("s1-3ab~", "1", "confirmed", "3.0", "4.0", "12.0", "-1.5", "2.0", "-0.2",
                                           "2.5", "13.0", "2.5"));
  EXPECT_THAT(Words(lines[2]), ElementsAre("s1-3ab~", "2", "tentative", "-123.4", "56.8", "-9.5", "-1.5", "2.0", "-0.2",
                                           "2.5", "136.2", "0.0"));
  // Text columns start under their header, numbers end under theirs.
  const std::vector<Token> header = Tokens(lines[0]);
  for (int row : {1, 2}) {
    const std::vector<Token> cells = Tokens(lines[row]);
    ASSERT_EQ(cells.size(), header.size());
    for (size_t i = 0; i < header.size(); ++i) {
      const bool text = header[i].text == "session" || header[i].text == "status";
      EXPECT_EQ(text ? cells[i].begin : cells[i].end, text ? header[i].begin : header[i].end) << header[i].text;
    }
  }
  for (const std::string& line : lines) EXPECT_LE(line.size(), 79u) << line;
  EXPECT_EQ(lines[3], std::string("session ") + kSession + ": last frame 0.4 s ago, 2 tracks");
}

TEST_F(TrackTableTest, ANarrowerTerminalLeavesColumnsOutInTheDocumentedOrder) {
  const std::vector<std::pair<int, std::vector<std::string>>> cases = {
      {80, {"session", "id", "status", "x", "y", "z", "vx", "vy", "vz", "speed", "range", "age"}},
      {70, {"session", "id", "status", "x", "y", "z", "speed", "range", "age"}},
      {60, {"session", "id", "status", "x", "y", "speed", "range", "age"}},
      {50, {"id", "status", "x", "y", "speed", "range", "age"}},
      {40, {"id", "status", "speed", "range", "age"}},
  };
  for (const auto& [columns, header] : cases) {
    SCOPED_TRACE(columns);
    const std::vector<std::string> lines =
        Lines(columns, absl::Seconds(5), {"session " + std::string(kSession) + " is gone from the server: retrying"});
    EXPECT_EQ(Words(lines[0]), header);
    EXPECT_EQ(Words(lines[1]).size(), header.size());
    for (const std::string& line : lines) EXPECT_LT(static_cast<int>(line.size()), columns) << line;
  }
  // Too narrow even for the kept columns: every line cut.
  for (const std::string& line : Lines(20, absl::Seconds(5), {"a long message of the station"})) {
    EXPECT_LE(line.size(), 19u) << line;
  }
}

TEST_F(TrackTableTest, AStoppedFeedIsStaleAndAnEndedSessionLosesItsRows) {
  EXPECT_THAT(Lines(80, absl::Seconds(2)).back(), Not(HasSubstr("STALE")));
  EXPECT_THAT(Lines(80, absl::Milliseconds(2100)).back(), HasSubstr("last frame 2.1 s ago, 2 tracks  STALE"));
  // Too long with the owner: the id without it, STALE kept.
  EXPECT_EQ(Lines(60, absl::Seconds(3)).back(), "session s1-3ab7d81c: last frame 3.0 s ago, 2 tracks  STALE");
  sessions_[kSession].ended = true;
  const std::vector<std::string> ended = Lines(80, absl::Seconds(3));
  ASSERT_EQ(ended.size(), 2u);  // the header and the status line
  EXPECT_EQ(ended[1], std::string("session ") + kSession + ": ended, last frame 3.0 s ago");
}

TEST_F(TrackTableTest, TooFewRowsCutTheTracksAndSayHowManyAreLeftOut) {
  std::vector<Eigen::Vector3d> many;
  for (int i = 0; i < 10; ++i) many.emplace_back(i, 0.0, 10.0);
  board_.Update(kSession, FrameAt(4'000'000'000, many));
  const std::vector<std::string> lines =
      TableLines(board_, sessions_, {"reconnecting in 0.5 s"}, kArrived, TableScreen{80, 6});
  ASSERT_EQ(lines.size(), 6u);
  // Confirmed tracks (odd ids here) first: the tentative ones are cut.
  EXPECT_EQ(Words(lines[1])[1], "1");
  EXPECT_EQ(Words(lines[2])[1], "3");
  EXPECT_EQ(lines[3], "... and 8 more tracks");
  EXPECT_THAT(lines[4], HasSubstr("10 tracks"));
  EXPECT_EQ(lines[5], "reconnecting in 0.5 s");
}

TEST_F(TrackTableTest, ConfirmedTracksComeFirstThenDormantThenTentativeAcrossSessions) {
  const auto frame = [](std::vector<TrackStatus> statuses) {
    PerceptionFrame f;
    f.t_ns = 4'000'000'000;
    for (size_t i = 0; i < statuses.size(); ++i) {
      TrackEstimate t;
      t.track_id = static_cast<int64_t>(i) + 1;
      t.t_ns = f.t_ns;
      t.status = statuses[i];
      t.position = Eigen::Vector3d(1.0 + i, 0.0, 10.0);
      f.tracks.push_back(t);
    }
    return wire::EncodeFrame(f);
  };
  const std::string other = "s2-0123abcd@127.0.0.1:50051";
  board_.Update(kSession, frame({TrackStatus::kTentative, TrackStatus::kDormant, TrackStatus::kConfirmed}));
  board_.Update(other, frame({TrackStatus::kConfirmed, TrackStatus::kTentative}));
  sessions_[other].last_frame = kArrived;
  const std::vector<std::string> lines = Lines(80);
  ASSERT_GE(lines.size(), 6u);
  std::vector<std::string> order;
  for (size_t i = 1; i <= 5; ++i) order.push_back(Words(lines[i])[0].substr(0, 2) + "/" + Words(lines[i])[1]);
  EXPECT_THAT(order, ElementsAre("s1/3", "s2/1", "s1/2", "s1/1", "s2/2"));
}

TEST_F(TrackTableTest, ValuesTooWideForTheirColumnAreNeverShownCut) {
  board_.Update(kSession, FrameAt(4'000'000'000, {{123456.7, 1234567.0, -0.04}}));
  const std::vector<std::string> words = Words(Lines(80)[1]);
  EXPECT_EQ(words[3], "123457");  // no decimal
  EXPECT_EQ(words[4], "######");  // not even without one
  EXPECT_EQ(words[5], "0.0");     // not "-0.0"
}

}  // namespace
}  // namespace uavtrack::client::track_table_test
