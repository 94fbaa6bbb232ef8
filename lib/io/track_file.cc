#include "lib/io/track_file.h"

#include <cmath>
#include <set>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "lib/io/text_file.h"

namespace uavtrack::io {
namespace {

constexpr int kFields = 9;

// The order and uniqueness rules shared by the reader and the writer: rows in
// non-decreasing t_ns, each track id at most once per time. `ids_at_time`
// holds the ids seen at `previous`'s time.
absl::Status CheckNextRow(const TrackEstimate* previous, const TrackEstimate& row,
                          std::set<int64_t>& ids_at_time) {
  if (!row.position.allFinite() || !row.velocity.allFinite()) {
    return absl::InvalidArgumentError(
        absl::StrCat("track ", row.track_id, ": position or velocity is not finite"));
  }
  if (previous != nullptr && row.t_ns < previous->t_ns) {
    return absl::InvalidArgumentError(
        absl::StrCat("t_ns ", row.t_ns, " is before the previous row's ", previous->t_ns));
  }
  if (previous == nullptr || row.t_ns != previous->t_ns) ids_at_time.clear();
  if (!ids_at_time.insert(row.track_id).second) {
    return absl::InvalidArgumentError(
        absl::StrCat("track ", row.track_id, " appears twice at t_ns ", row.t_ns));
  }
  return absl::OkStatus();
}

}  // namespace

std::string FormatTrackRow(const TrackEstimate& r) {
  const Eigen::Vector3d& p = r.position;
  const Eigen::Vector3d& v = r.velocity;
  return absl::StrCat(r.t_ns, ",", r.track_id, ",", FormatDoubles({p.x(), p.y(), p.z(), v.x(), v.y(), v.z()}, ","),
                      ",", TrackStatusName(r.status));
}

absl::Status WriteTrackFile(const std::string& path, const std::vector<TrackEstimate>& rows) {
  std::string text = absl::StrCat(kTrackHeader, "\n");
  std::set<int64_t> ids_at_time;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (absl::Status s = CheckNextRow(i == 0 ? nullptr : &rows[i - 1], rows[i], ids_at_time); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": row ", i, ": ", s.message()));
    }
    absl::StrAppend(&text, FormatTrackRow(rows[i]), "\n");
  }
  return WriteTextFileAtomically(path, text);
}

absl::StatusOr<std::vector<TrackEstimate>> ReadTrackFile(const std::string& path) {
  absl::StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  absl::StatusOr<std::vector<TextLine>> lines = CsvRows(path, *text, kTrackHeader);
  if (!lines.ok()) return lines.status();
  static constexpr const char* kNames[kFields] = {"t_ns", "track_id", "x",  "y",     "z",
                                                  "vx",   "vy",       "vz", "status"};
  std::vector<TrackEstimate> rows;
  std::set<int64_t> ids_at_time;
  for (const TextLine& line : *lines) {
    auto fail = [&](absl::string_view message) { return LineError(path, line.number, message); };
    const std::vector<absl::string_view> f = absl::StrSplit(line.text, ',');
    if (f.size() != kFields) return fail(absl::StrCat("expected ", kFields, " fields, got ", f.size()));
    TrackEstimate row;
    absl::StatusOr<int64_t> t = ParseInt64(kNames[0], f[0]);
    if (!t.ok()) return fail(t.status().message());
    absl::StatusOr<int64_t> id = ParseInt64(kNames[1], f[1]);
    if (!id.ok()) return fail(id.status().message());
    row.t_ns = *t;
    row.track_id = *id;
    double v[6];
    for (int i = 0; i < 6; ++i) {
      absl::StatusOr<double> x = ParseDouble(kNames[2 + i], f[2 + i]);
      if (!x.ok()) return fail(x.status().message());
      // Named here, before the row check, so the message says which column.
      if (!std::isfinite(*x)) return fail(absl::StrCat(kNames[2 + i], ": not finite: '", f[2 + i], "'"));
      v[i] = *x;
    }
    row.position = Eigen::Vector3d(v[0], v[1], v[2]);
    row.velocity = Eigen::Vector3d(v[3], v[4], v[5]);
    if (!ParseTrackStatus(absl::StripAsciiWhitespace(f[8]), &row.status)) {
      return fail(absl::StrCat("status: expected tentative, confirmed or dormant, got '", f[8], "'"));
    }
    if (absl::Status s = CheckNextRow(rows.empty() ? nullptr : &rows.back(), row, ids_at_time); !s.ok()) {
      return fail(s.message());
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace uavtrack::io
