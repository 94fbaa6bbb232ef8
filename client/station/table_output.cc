#include "client/station/table_output.h"

#include <unistd.h>

#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/time/clock.h"
#include "lib/cli/terminal.h"

namespace uavtrack::client {
namespace {

// ECMA-48 control sequences (ECMA-48 5th edition, 8.3): CUP (cursor home),
// EL 0 (erase to the end of the line), ED 0 (erase below); and xterm's
// private modes 1049 (alternate screen) and 25 (cursor shown), as in
// xterm's "ctlseqs" document.
constexpr char kHome[] = "\x1b[H";
constexpr char kClearToEnd[] = "\x1b[K";
constexpr char kClearBelow[] = "\x1b[J";
constexpr char kEnterAlternate[] = "\x1b[?1049h\x1b[?25l";
constexpr char kLeaveAlternate[] = "\x1b[?25h\x1b[?1049l";
constexpr absl::Duration kFrameRedraw = absl::Milliseconds(100);

class TableOutput : public FrameSink {
 public:
  TableOutput(std::FILE* out, TableOptions options) : out_(out), options_(std::move(options)) {}

  absl::Status Received(const std::string& session, const v1::TrackFrame& /*frame*/) override {
    sessions_[session].last_frame = options_.now();
    return absl::OkStatus();
  }
  absl::Status Took(const std::string& /*session*/, const v1::TrackFrame& /*frame*/, const TrackBoard& board) override {
    const absl::Time now = options_.now();
    if (now - drawn_ >= kFrameRedraw) Draw(board, now);
    return absl::OkStatus();
  }
  absl::Status Tick(const TrackBoard& board, absl::Time now) override {
    Draw(board, now);
    return absl::OkStatus();
  }
  absl::Status Ended(const std::string& session, FollowEnd why, const TrackBoard& board) override {
    SessionLiveness& liveness = sessions_[session];
    (why == FollowEnd::kStopped ? liveness.unfollowed : liveness.ended) = true;
    Draw(board, options_.now());
    return absl::OkStatus();
  }
  bool Shows(const std::string& line, bool announce, const TrackBoard& board) override {
    if (closed_) return false;
    said_.push_back(line);
    while (said_.size() > options_.messages) said_.pop_front();
    Draw(board, options_.now());
    return announce || options_.stderr_on_terminal;
  }
  absl::Status Close(const TrackBoard& /*board*/) override {
    closed_ = true;
    if (!drawing_) return absl::OkStatus();
    // The last drawing again on the normal screen, as plain lines.
    std::string text = kLeaveAlternate;
    for (const std::string& line : last_) text += line + "\n";
    std::fputs(text.c_str(), out_);
    std::fflush(out_);
    return absl::OkStatus();
  }

 private:
  void Draw(const TrackBoard& board, absl::Time now) {
    if (closed_) return;
    drawn_ = now;
    last_ = TableLines(board, sessions_, std::vector<std::string>(said_.begin(), said_.end()), now, options_.screen());
    std::string text = drawing_ ? kHome : std::string(kEnterAlternate) + kHome;
    drawing_ = true;
    // Every line is narrower than the screen (TableLines): clearing to its
    // end never meets a terminal waiting to wrap.
    for (size_t i = 0; i < last_.size(); ++i) {
      text += last_[i] + kClearToEnd;
      if (i + 1 < last_.size()) text += "\n";
    }
    text += kClearBelow;
    std::fputs(text.c_str(), out_);
    std::fflush(out_);
  }

  std::FILE* const out_;
  const TableOptions options_;
  std::map<std::string, SessionLiveness> sessions_;
  std::deque<std::string> said_;
  std::vector<std::string> last_;  // the lines last drawn
  absl::Time drawn_ = absl::InfinitePast();
  bool drawing_ = false;  // on the alternate screen
  bool closed_ = false;   // the last drawing printed: nothing more
};

}  // namespace

std::unique_ptr<FrameSink> MakeTableOutput(std::FILE* out) {
  TableOptions options;
  options.stderr_on_terminal = isatty(STDERR_FILENO) != 0;
  const int fd = fileno(out);
  options.screen = [fd] { return TableScreen{cli::TerminalColumns(fd), cli::TerminalRows(fd)}; };
  return MakeTableOutput(out, std::move(options));
}

std::unique_ptr<FrameSink> MakeTableOutput(std::FILE* out, TableOptions options) {
  if (!options.screen) options.screen = [] { return TableScreen{}; };
  return std::make_unique<TableOutput>(out, std::move(options));
}

}  // namespace uavtrack::client
