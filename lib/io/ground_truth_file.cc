#include "lib/io/ground_truth_file.h"

#include <cmath>
#include <set>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "lib/io/text_file.h"

namespace uavtrack::io {

absl::Status CheckScanTruth(absl::Span<const TargetTruth> rows) {
  std::set<int64_t> ids;
  for (const TargetTruth& row : rows) {
    if (!row.position.allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("target ", row.target_id, ": position is not finite"));
    }
    if (!ids.insert(row.target_id).second) {
      return absl::InvalidArgumentError(absl::StrCat("target ", row.target_id, " appears twice in one scan"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<TargetTruth>> ReadGroundTruthFile(const std::string& path,
                                                             std::vector<int>* line_numbers) {
  absl::StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  // The header decides the format: with `visible` (a recorded log's) or
  // without (plain MOT truth, every row visible).
  std::vector<TextLine> lines = DataLines(*text);
  const absl::string_view header = lines.empty() ? absl::string_view() : absl::StripAsciiWhitespace(lines[0].text);
  const bool plain = header == kPlainGroundTruthHeader;
  if (!plain && header != kGroundTruthHeader) {
    return LineError(path, lines.empty() ? 1 : lines[0].number,
                     absl::StrCat("expected the header '", kGroundTruthHeader, "' or '", kPlainGroundTruthHeader,
                                  "'"));
  }
  lines.erase(lines.begin());
  const size_t fields = plain ? 5 : 6;
  std::vector<TargetTruth> rows;
  std::set<int64_t> ids_at_time;
  for (const TextLine& line : lines) {
    const std::vector<absl::string_view> f = absl::StrSplit(line.text, ',');
    if (f.size() != fields) {
      return LineError(path, line.number, absl::StrCat("expected ", fields, " fields, got ", f.size()));
    }
    TargetTruth row;
    auto fail = [&](const absl::Status& s) { return LineError(path, line.number, s.message()); };
    absl::StatusOr<int64_t> t = ParseInt64("t_ns", f[0]);
    if (!t.ok()) return fail(t.status());
    absl::StatusOr<int64_t> id = ParseInt64("target_id", f[1]);
    if (!id.ok()) return fail(id.status());
    row.t_ns = *t;
    row.target_id = *id;
    for (int a = 0; a < 3; ++a) {
      absl::StatusOr<double> v = ParseDouble(std::string(1, static_cast<char>('x' + a)), f[2 + a]);
      if (!v.ok()) return fail(v.status());
      if (!std::isfinite(*v)) return LineError(path, line.number, "position is not finite");
      row.position[a] = *v;
    }
    if (plain) {
      row.visible = true;
    } else {
      const absl::string_view visible = absl::StripAsciiWhitespace(f[5]);
      if (visible != "0" && visible != "1") {
        return LineError(path, line.number, absl::StrCat("visible: expected 0 or 1, got '", f[5], "'"));
      }
      row.visible = visible == "1";
    }
    if (!rows.empty() && row.t_ns < rows.back().t_ns) {
      return LineError(path, line.number, absl::StrCat("t_ns ", row.t_ns, " is before the previous row's ",
                                                       rows.back().t_ns));
    }
    if (rows.empty() || row.t_ns != rows.back().t_ns) ids_at_time.clear();
    if (!ids_at_time.insert(row.target_id).second) {
      return LineError(path, line.number,
                       absl::StrCat("target ", row.target_id, " appears twice at t_ns ", row.t_ns));
    }
    rows.push_back(row);
    if (line_numbers != nullptr) line_numbers->push_back(line.number);
  }
  return rows;
}

std::string FormatGroundTruthRow(const TargetTruth& r) {
  return absl::StrCat(r.t_ns, ",", r.target_id, ",", FormatDoubles({r.position.x(), r.position.y(), r.position.z()}, ","),
                      ",", r.visible ? 1 : 0);
}

absl::Status WriteGroundTruthFile(const std::string& path, const std::vector<TargetTruth>& rows) {
  std::string text = absl::StrCat(kGroundTruthHeader, "\n");
  for (const TargetTruth& r : rows) absl::StrAppend(&text, FormatGroundTruthRow(r), "\n");
  return WriteTextFileAtomically(path, text);
}

}  // namespace uavtrack::io
