// The ground station's table and track files driven in process, as the
// station drives them (frame_sink.h): what the table leaves on a screen
// after each drawing, and track files that read back after every frame,
// before they are closed.
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "client/station/file_outputs.h"
#include "client/station/table_output.h"
#include "client/station/track_table.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/track_file.h"
#include "lib/wire/frame_codec.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::client::station_outputs_test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

v1::TrackFrame FrameAt(int64_t t_ns, int tracks, double x = 1.0) {
  PerceptionFrame frame;
  frame.t_ns = t_ns;
  for (int id = 1; id <= tracks; ++id) {
    TrackEstimate t;
    t.track_id = id;
    t.t_ns = t_ns;
    t.status = TrackStatus::kConfirmed;
    t.position = Eigen::Vector3d(x * id, 2.0, 3.0);
    frame.tracks.push_back(t);
  }
  return wire::EncodeFrame(frame);
}

// A screen of `rows` lines that applies what the table writes: printable
// characters, "\n" (a terminal with ONLCR: the next line's start), cursor
// home, erase to the end of the line, erase below; the alternate screen
// and the cursor's visibility change nothing here. Any other control
// sequence fails the test.
class Screen {
 public:
  explicit Screen(int rows) : lines_(rows) {}
  void Apply(const std::string& text) {
    for (size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++row_, col_ = 0;
      } else if (text[i] == '\x1b') {
        const size_t end = text.find_first_of("HJKhl", i);
        ASSERT_NE(end, std::string::npos);
        const std::string sequence = text.substr(i, end + 1 - i);
        i = end;
        if (sequence == "\x1b[H") {
          row_ = col_ = 0;
        } else if (sequence == "\x1b[K") {
          lines_[row_].resize(std::min(lines_[row_].size(), col_));
        } else if (sequence == "\x1b[J") {
          lines_[row_].resize(std::min(lines_[row_].size(), col_));
          for (size_t r = row_ + 1; r < lines_.size(); ++r) lines_[r].clear();
        } else {
          ASSERT_TRUE(sequence == "\x1b[?1049h" || sequence == "\x1b[?1049l" || sequence == "\x1b[?25l" ||
                      sequence == "\x1b[?25h")
              << sequence.substr(1);
        }
      } else {
        ASSERT_LT(row_, lines_.size());
        std::string& line = lines_[row_];
        if (line.size() <= col_) line.resize(col_ + 1, ' ');
        line[col_++] = text[i];
      }
    }
  }
  // The lines down to the last one not empty.
  std::vector<std::string> Shown() const {
    std::vector<std::string> shown = lines_;
    while (!shown.empty() && shown.back().empty()) shown.pop_back();
    return shown;
  }

 private:
  std::vector<std::string> lines_;
  size_t row_ = 0, col_ = 0;
};

// The table drawing into a memory stream, on a screen of 80 x 24, at a
// clock the test moves.
class TableOutputTest : public ::testing::Test {
 protected:
  TableOutputTest() : stream_(open_memstream(&buffer_, &size_)) {
    TableOptions options;
    options.screen = [] { return TableScreen{80, 24}; };
    options.now = [this] { return now_; };
    options.stderr_on_terminal = true;
    table_ = MakeTableOutput(stream_, options);
  }
  ~TableOutputTest() override {
    std::fclose(stream_);
    std::free(buffer_);
  }
  // What was written since the last call.
  std::string Written() {
    std::fflush(stream_);
    const std::string text(buffer_ + read_, size_ - read_);
    read_ = size_;
    return text;
  }
  void Frame(const std::string& session, const v1::TrackFrame& frame) {
    ASSERT_TRUE(table_->Received(session, frame).ok());
    if (board_.Update(session, frame)) {
      ASSERT_TRUE(table_->Took(session, frame, board_).ok());
    }
  }

  char* buffer_ = nullptr;
  size_t size_ = 0, read_ = 0;
  std::FILE* stream_;
  absl::Time now_ = absl::FromUnixSeconds(1'700'000'000);
  TrackBoard board_;
  std::unique_ptr<FrameSink> table_;
};

TEST_F(TableOutputTest, EachDrawingLeavesExactlyTheTableOnTheScreen) {
  Screen screen(24);
  Frame("s1", FrameAt(1'000'000'000, 3));
  const std::string first = Written();
  EXPECT_THAT(first, StartsWith("\x1b[?1049h"));  // the alternate screen
  EXPECT_EQ(first.find("\x1b[2J"), std::string::npos) << "no blanking: no flicker";
  screen.Apply(first);
  EXPECT_EQ(screen.Shown().size(), 5u);  // header, 3 tracks, status
  // Fewer tracks, then a message, then the session's end: nothing stays of
  // a longer drawing.
  now_ += absl::Seconds(1);
  Frame("s1", FrameAt(2'000'000'000, 1, 12345.0));
  std::string text = Written();
  screen.Apply(text);
  EXPECT_THAT(text, StartsWith("\x1b[H"));
  EXPECT_EQ(screen.Shown(), TableLines(board_, {{"s1", {now_, false}}}, {}, now_, TableScreen{80, 24}));
  EXPECT_TRUE(table_->Shows("session s1 ended (closed): closed", /*announce=*/false, board_));
  ASSERT_TRUE(table_->Ended("s1", FollowEnd::kEnded, board_).ok());
  screen.Apply(Written());
  EXPECT_THAT(screen.Shown(), ElementsAre(HasSubstr("session"), "session s1: ended, last frame 0.0 s ago",
                                          "session s1 ended (closed): closed"));
}

// A station stopped by a signal has not seen its sessions end: the last
// table keeps their tracks, says they are no longer followed, and never
// turns STALE.
TEST_F(TableOutputTest, AStationStoppedKeepsTheRowsOfASessionThatMayGoOn) {
  Screen screen(24);
  Frame("s1", FrameAt(1'000'000'000, 3));
  screen.Apply(Written());
  ASSERT_TRUE(table_->Ended("s1", FollowEnd::kStopped, board_).ok());
  now_ += absl::Seconds(3);
  ASSERT_TRUE(table_->Tick(board_, now_).ok());
  screen.Apply(Written());
  EXPECT_EQ(screen.Shown().size(), 5u);  // header, 3 tracks, status
  EXPECT_EQ(screen.Shown().back(), "session s1: not followed (station stopped), last frame 3.0 s ago, 3 tracks");
}

TEST_F(TableOutputTest, ATickRedrawsWithoutFramesSoAStoppedFeedShowsStale) {
  Screen screen(24);
  Frame("s1", FrameAt(1'000'000'000, 2));
  screen.Apply(Written());
  now_ += absl::Seconds(3);
  ASSERT_TRUE(table_->Tick(board_, now_).ok());
  screen.Apply(Written());
  EXPECT_EQ(screen.Shown().back(), "session s1: last frame 3.0 s ago, 2 tracks  STALE");
}

TEST_F(TableOutputTest, AtCloseTheLastDrawingIsPrintedOnTheNormalScreenAndNothingAfter) {
  Frame("s1", FrameAt(1'000'000'000, 2));
  EXPECT_TRUE(table_->Shows("subscribed to session s1", /*announce=*/true, board_));
  const std::vector<std::string> last =
      TableLines(board_, {{"s1", {now_, false}}}, {"subscribed to session s1"}, now_, TableScreen{80, 24});
  Written();
  ASSERT_TRUE(table_->Close(board_).ok());
  std::string want = "\x1b[?25h\x1b[?1049l";
  for (const std::string& line : last) want += line + "\n";
  EXPECT_EQ(Written(), want);
  EXPECT_FALSE(table_->Shows("late", /*announce=*/false, board_));
  ASSERT_TRUE(table_->Tick(board_, now_).ok());
  EXPECT_EQ(Written(), "");
}

TEST(TableOutputStderrTest, LinesForAnotherStderrAreShownAndStillWritten) {
  char* buffer = nullptr;
  size_t size = 0;
  std::FILE* stream = open_memstream(&buffer, &size);
  TableOptions options;
  options.stderr_on_terminal = false;  // stderr to a file: the table is not disturbed
  std::unique_ptr<FrameSink> table = MakeTableOutput(stream, options);
  TrackBoard board;
  EXPECT_FALSE(table->Shows("reconnecting in 0.5 s", /*announce=*/false, board));
  EXPECT_TRUE(table->Shows("subscribed to session s1", /*announce=*/true, board));
  std::fflush(stream);
  EXPECT_THAT(std::string(buffer, size), HasSubstr("reconnecting in 0.5 s"));
  std::fclose(stream);
  std::free(buffer);
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(TrackFilesTest, TheCsvReadsBackAfterEveryFrameBeforeItIsClosed) {
  const std::string dir = testing_util::MakeTempDir();
  std::unique_ptr<FrameSink> csv = MakeCsvOutput(dir + "/tracks.csv", /*several=*/false);
  TrackBoard board;
  size_t rows = 0;
  for (int k = 1; k <= 3; ++k) {
    const v1::TrackFrame frame = FrameAt(k * 100'000'000, k);
    ASSERT_TRUE(board.Update("s1", frame));
    ASSERT_TRUE(csv->Took("s1", frame, board).ok());
    rows += k;
    absl::StatusOr<std::vector<TrackEstimate>> read = io::ReadTrackFile(dir + "/tracks.csv");
    ASSERT_TRUE(read.ok()) << read.status();
    EXPECT_EQ(read->size(), rows);
  }
  // The file is what WriteTrackFile writes for the same rows.
  ASSERT_TRUE(io::WriteTrackFile(dir + "/want.csv", board.rows("s1")).ok());
  EXPECT_EQ(Slurp(dir + "/tracks.csv"), Slurp(dir + "/want.csv"));

  // A replacing session continues the file; one whose times go back gets
  // its own, so that each stays in time order.
  ASSERT_TRUE(csv->Took("s2", FrameAt(400'000'000, 1), board).ok());
  ASSERT_TRUE(csv->Took("s3", FrameAt(100'000'000, 2), board).ok());
  ASSERT_TRUE(csv->Close(board).ok());
  EXPECT_EQ(io::ReadTrackFile(dir + "/tracks.csv")->size(), rows + 1);
  EXPECT_EQ(io::ReadTrackFile(dir + "/tracks-s3.csv")->size(), 2u);
}

TEST(TrackFilesTest, ARowTheCsvCannotHoldIsLeftOutAndReported) {
  const std::string dir = testing_util::MakeTempDir();
  std::unique_ptr<FrameSink> csv = MakeCsvOutput(dir + "/tracks.csv", /*several=*/true);
  v1::TrackFrame frame = FrameAt(100'000'000, 2);
  frame.mutable_tracks(1)->mutable_position()->set_x(std::numeric_limits<double>::quiet_NaN());
  TrackBoard board;
  const absl::Status status = csv->Took("s1", frame, board);
  EXPECT_THAT(std::string(status.message()), HasSubstr("tracks-s1.csv: left out track 2"));
  absl::StatusOr<std::vector<TrackEstimate>> read = io::ReadTrackFile(dir + "/tracks-s1.csv");
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->size(), 1u);
}

TEST(TrackFilesTest, JsonLinesAreWrittenAsFramesCome) {
  const std::string dir = testing_util::MakeTempDir();
  absl::StatusOr<std::unique_ptr<FrameSink>> jsonl = MakeJsonlOutput(dir + "/tracks.jsonl");
  ASSERT_TRUE(jsonl.ok());
  TrackBoard board;
  ASSERT_TRUE((*jsonl)->Took("s1", FrameAt(100'000'000, 2), board).ok());
  EXPECT_EQ(Slurp(dir + "/tracks.jsonl"), TrackBoard::JsonLines("s1", FrameAt(100'000'000, 2)));
  EXPECT_THAT(std::string(MakeJsonlOutput(dir + "/none/x.jsonl").status().message()),
              HasSubstr("cannot create " + dir + "/none/x.jsonl (--jsonl)"));
}

}  // namespace
}  // namespace uavtrack::client::station_outputs_test
