// Small text formats (CSV, TUM) read line by line, with errors a person can
// act on: "dir/scans.csv:17: t_ns: not an integer: '12a'".
#ifndef UAVTRACK_IO_TEXT_FILE_H_
#define UAVTRACK_IO_TEXT_FILE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace uavtrack::io {

// The whole file; NotFound when it cannot be opened, InvalidArgument for a
// directory.
absl::StatusOr<std::string> ReadTextFile(const std::string& path);

// Writes `text` to path.tmp, then renames it over `path`, so that a reader
// never sees half a file.
absl::Status WriteTextFileAtomically(const std::string& path, absl::string_view text);

// Creates `dir` and its missing parents; an existing directory is fine.
// PermissionDenied naming the directory when access is denied,
// FailedPrecondition when it cannot be made otherwise (e.g. a file is in
// the way).
absl::Status CreateDirectories(const std::string& dir);

// One non-blank line of a file and its 1-based number.
struct TextLine {
  int number = 0;
  absl::string_view text;  // without the line ending
};

// Lines of `text`, "\n" or "\r\n" terminated, skipping blank lines and lines
// whose first non-blank character is '#'.
std::vector<TextLine> DataLines(absl::string_view text);

// The data lines of CSV `text`, read from `path`, after its first data line,
// which must be exactly `header`; InvalidArgument naming the file and line
// otherwise.
absl::StatusOr<std::vector<TextLine>> CsvRows(absl::string_view path, absl::string_view text,
                                              absl::string_view header);

// InvalidArgument "path:line: message".
absl::Status LineError(absl::string_view path, int line, absl::string_view message);

// Field parsers; the error names the field and quotes the text.
absl::StatusOr<int64_t> ParseInt64(absl::string_view field_name, absl::string_view text);
absl::StatusOr<double> ParseDouble(absl::string_view field_name, absl::string_view text);

// The shortest text that ParseDouble reads back as exactly `value`, every
// bit (std::to_chars' shortest round-trip form: "0.1", "0.30000000000000004",
// "1e+300", "5e-324", "-0"). What every file writer here uses for a double,
// so that a file read back gives the numbers that were written: re-reading
// rounded detections, say, would change what a tracker does with them.
std::string FormatDouble(double value);

// FormatDouble of each value, joined by `separator`.
std::string FormatDoubles(absl::Span<const double> values, absl::string_view separator);

// Seconds written as a decimal ("1700000000.100000000") to nanoseconds,
// exactly: a double holds UNIX time only to ~0.2 us. Accepts a sign and up to
// nine fractional digits; exponent forms go through double.
absl::StatusOr<int64_t> ParseSecondsAsNs(absl::string_view field_name, absl::string_view text);

// Nanoseconds as seconds with nine decimals, the inverse of ParseSecondsAsNs.
std::string FormatNsAsSeconds(int64_t t_ns);

}  // namespace uavtrack::io

#endif  // UAVTRACK_IO_TEXT_FILE_H_
