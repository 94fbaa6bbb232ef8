#include "client/station/track_table.h"

#include <algorithm>
#include <iterator>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace uavtrack::client {
namespace {

enum class Field { kSession, kId, kStatus, kX, kY, kZ, kVx, kVy, kVz, kSpeed, kRange, kAge };

struct Column {
  Field field;
  const char* header;
  int width;
  bool left;      // text left-aligned, numbers right-aligned, header as its column
  int drop_rank;  // 0: kept; else left out in increasing rank when too wide
};

// The layout of track_table.h: 79 characters with one space between columns.
constexpr Column kColumns[] = {
    {Field::kSession, "session", 7, true, 3},
    {Field::kId, "id", 5, false, 0},
    {Field::kStatus, "status", 9, true, 0},
    {Field::kX, "x", 6, false, 4},
    {Field::kY, "y", 6, false, 4},
    {Field::kZ, "z", 5, false, 2},
    {Field::kVx, "vx", 5, false, 1},
    {Field::kVy, "vy", 5, false, 1},
    {Field::kVz, "vz", 5, false, 1},
    {Field::kSpeed, "speed", 5, false, 0},
    {Field::kRange, "range", 5, false, 0},
    {Field::kAge, "age", 5, false, 0},
};
constexpr int kMaxDropRank = 4;
constexpr int kDefaultColumns = 80;

int LineWidth(const std::vector<const Column*>& columns) {
  int width = columns.empty() ? 0 : -1;
  for (const Column* c : columns) width += c->width + 1;
  return width;
}

// Every column, less those of the lowest ranks until the rest fit `width`.
std::vector<const Column*> ColumnsFitting(int width) {
  std::vector<const Column*> columns;
  for (int dropped = 0; dropped <= kMaxDropRank; ++dropped) {
    columns.clear();
    for (const Column& c : kColumns) {
      if (c.drop_rank == 0 || c.drop_rank > dropped) columns.push_back(&c);
    }
    if (LineWidth(columns) <= width) break;
  }
  return columns;
}

// A number in `width` characters: one decimal, else none, else '#'s (a
// value too large to show is never shown cut).
std::string FitNumber(double value, int width) {
  for (std::string text : {absl::StrFormat("%.1f", value), absl::StrFormat("%.0f", value)}) {
    // A small negative value rounded to zero shows as zero, not "-0.0".
    if (text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
    if (static_cast<int>(text.size()) <= width) return text;
  }
  return std::string(width, '#');
}

// Text in `width` characters, cut with a '~' when longer.
std::string FitText(absl::string_view text, int width) {
  if (static_cast<int>(text.size()) <= width) return std::string(text);
  return absl::StrCat(text.substr(0, std::max(width - 1, 0)), "~");
}

std::string LocalId(absl::string_view session) { return std::string(session.substr(0, session.find('@'))); }

std::string CellText(const Column& column, const std::string& session, const TrackBoard::LatestTrack& track) {
  const TrackEstimate& t = track.estimate;
  switch (column.field) {
    case Field::kSession:
      return FitText(LocalId(session), column.width);
    case Field::kId: {
      const std::string id = absl::StrCat(t.track_id);
      return static_cast<int>(id.size()) <= column.width ? id : std::string(column.width, '#');
    }
    case Field::kStatus:
      return FitText(TrackStatusName(t.status), column.width);
    case Field::kX:
      return FitNumber(t.position.x(), column.width);
    case Field::kY:
      return FitNumber(t.position.y(), column.width);
    case Field::kZ:
      return FitNumber(t.position.z(), column.width);
    case Field::kVx:
      return FitNumber(t.velocity.x(), column.width);
    case Field::kVy:
      return FitNumber(t.velocity.y(), column.width);
    case Field::kVz:
      return FitNumber(t.velocity.z(), column.width);
    case Field::kSpeed:
      return FitNumber(t.velocity.norm(), column.width);
    case Field::kRange:
      return FitNumber(track.range_m, column.width);
    case Field::kAge:
      return FitNumber(track.age_s, column.width);
  }
  return "";
}

std::string Aligned(const Column& column, const std::string& text) {
  return column.left ? absl::StrFormat("%-*s", column.width, text) : absl::StrFormat("%*s", column.width, text);
}

// The line of `cells` under the header: both go through here.
std::string JoinCells(const std::vector<const Column*>& columns, const std::vector<std::string>& cells) {
  std::vector<std::string> aligned;
  for (size_t i = 0; i < columns.size(); ++i) aligned.push_back(Aligned(*columns[i], cells[i]));
  std::string line = absl::StrJoin(aligned, " ");
  line.erase(line.find_last_not_of(' ') + 1);
  return line;
}

std::string Cut(std::string line, int width) {
  if (static_cast<int>(line.size()) > width) line.resize(std::max(width, 0));
  return line;
}

std::string StatusLine(const std::string& session, const SessionLiveness& liveness, size_t tracks, absl::Time now,
                       int width) {
  const std::string ago = absl::StrFormat("last frame %.1f s ago", absl::ToDoubleSeconds(now - liveness.last_frame));
  const std::string count = absl::StrCat(", ", tracks, tracks == 1 ? " track" : " tracks");
  const std::string local = LocalId(session);
  std::vector<std::string> choices;  // the first that fits
  if (liveness.ended) {
    for (const std::string& id : {session, local}) choices.push_back(absl::StrCat("session ", id, ": ended, ", ago));
  } else if (liveness.unfollowed) {
    for (const std::string& id : {session, local}) {
      choices.push_back(absl::StrCat("session ", id, ": not followed (station stopped), ", ago, count));
    }
    choices.push_back(absl::StrCat("session ", local, ": not followed, ", ago, count));
    choices.push_back(absl::StrCat("session ", local, ": not followed", count));
  } else {
    const std::string stale = now - liveness.last_frame > kStaleAfter ? "  STALE" : "";
    for (const std::string& id : {session, local}) choices.push_back(absl::StrCat("session ", id, ": ", ago, count, stale));
    choices.push_back(absl::StrCat("session ", local, ": ", ago, stale));
  }
  for (const std::string& line : choices) {
    if (static_cast<int>(line.size()) <= width) return line;
  }
  return Cut(choices.back(), width);
}

// Where a track's row goes: confirmed tracks first, then dormant, then
// tentative, so that when the rows are too few the tracks cut are the ones
// not yet (or no longer) reported as targets.
int RowRank(TrackStatus status) {
  switch (status) {
    case TrackStatus::kConfirmed:
      return 0;
    case TrackStatus::kDormant:
      return 1;
    case TrackStatus::kTentative:
      return 2;
  }
  return 3;
}

}  // namespace

std::vector<std::string> TableLines(const TrackBoard& board, const std::map<std::string, SessionLiveness>& sessions,
                                    const std::vector<std::string>& messages, absl::Time now, TableScreen screen) {
  const int width = (screen.columns > 0 ? screen.columns : kDefaultColumns) - 1;
  const std::vector<const Column*> columns = ColumnsFitting(width);
  std::vector<std::string> header;
  for (const Column* c : columns) header.push_back(c->header);
  std::vector<std::pair<int, std::string>> ranked_rows;
  std::vector<std::string> status;
  for (const auto& [session, liveness] : sessions) {
    const std::vector<TrackBoard::LatestTrack> latest =
        liveness.ended ? std::vector<TrackBoard::LatestTrack>() : board.Latest(session);
    for (const TrackBoard::LatestTrack& track : latest) {
      std::vector<std::string> cells;
      for (const Column* c : columns) cells.push_back(CellText(*c, session, track));
      ranked_rows.emplace_back(RowRank(track.estimate.status), Cut(JoinCells(columns, cells), width));
    }
    status.push_back(StatusLine(session, liveness, latest.size(), now, width));
  }
  std::stable_sort(ranked_rows.begin(), ranked_rows.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> rows;
  for (auto& [rank, row] : ranked_rows) rows.push_back(std::move(row));
  std::vector<std::string> said;
  for (const std::string& m : messages) said.push_back(Cut(m, width));
  if (screen.rows > 0) {
    // The header and the status lines first, then the messages, then tracks.
    const int room = screen.rows - 1 - static_cast<int>(status.size());
    if (static_cast<int>(said.size()) > std::max(room, 0)) said.erase(said.begin(), said.end() - std::max(room, 0));
    const int track_room = room - static_cast<int>(said.size());
    if (static_cast<int>(rows.size()) > std::max(track_room, 0)) {
      const size_t shown = std::max(track_room - 1, 0);
      const size_t more = rows.size() - shown;
      rows.resize(shown);
      if (track_room > 0) rows.push_back(Cut(absl::StrCat("... and ", more, " more tracks"), width));
    }
  }
  std::vector<std::string> lines = {Cut(JoinCells(columns, header), width)};
  lines.insert(lines.end(), rows.begin(), rows.end());
  lines.insert(lines.end(), status.begin(), status.end());
  lines.insert(lines.end(), said.begin(), said.end());
  if (screen.rows > 0 && static_cast<int>(lines.size()) > screen.rows) lines.resize(screen.rows);
  return lines;
}

}  // namespace uavtrack::client
