#include "lib/io/text_file.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace uavtrack::io {

absl::StatusOr<std::string> ReadTextFile(const std::string& path) {
  // A directory opens as a stream whose end lies at an absurd offset: the
  // read below would try to allocate that.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": is a directory, not a file"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  // One allocation of the file's size and one read into it: a stringstream
  // grows by doubling and copies again on str(), which for a 400 kB scan file
  // was most of its reading time (bench/io_benchmark.cc).
  std::string text;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  in.clear();  // a pipe cannot seek: read it from where it is
  in.seekg(0, std::ios::beg);
  in.clear();
  if (size > 0) {
    text.resize(static_cast<size_t>(size));
    in.read(text.data(), size);
    if (in.gcount() != size) return absl::DataLossError(absl::StrCat(path, ": read error"));
  }
  // A pipe, or a file that grew since tellg: read the rest too.
  char rest[4096];
  while (in.read(rest, sizeof(rest)) || in.gcount() > 0) text.append(rest, static_cast<size_t>(in.gcount()));
  if (in.bad()) return absl::DataLossError(absl::StrCat(path, ": read error"));
  return text;
}

absl::Status CreateDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    const std::string message =
        absl::StrCat(dir, ": cannot create the directory", ec ? ": " + ec.message() : std::string());
    return ec == std::errc::permission_denied ? absl::PermissionDeniedError(message)
                                              : absl::FailedPreconditionError(message);
  }
  return absl::OkStatus();
}

absl::Status WriteTextFileAtomically(const std::string& path, absl::string_view text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return absl::PermissionDeniedError(absl::StrCat(tmp, ": cannot create"));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) return absl::DataLossError(absl::StrCat(tmp, ": write failed"));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    return absl::PermissionDeniedError(absl::StrCat(path, ": cannot replace with ", tmp));
  }
  return absl::OkStatus();
}

std::vector<TextLine> DataLines(absl::string_view text) {
  std::vector<TextLine> lines;
  int number = 0;
  while (!text.empty()) {
    ++number;
    const size_t end = text.find('\n');
    absl::string_view line = text.substr(0, end);
    text = end == absl::string_view::npos ? absl::string_view() : text.substr(end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const absl::string_view stripped = absl::StripAsciiWhitespace(line);
    if (stripped.empty() || stripped.front() == '#') continue;
    lines.push_back({number, line});
  }
  return lines;
}

absl::StatusOr<std::vector<TextLine>> CsvRows(absl::string_view path, absl::string_view text,
                                              absl::string_view header) {
  std::vector<TextLine> lines = DataLines(text);
  if (lines.empty() || absl::StripAsciiWhitespace(lines[0].text) != header) {
    return LineError(path, lines.empty() ? 1 : lines[0].number,
                     absl::StrCat("expected the header '", header, "'"));
  }
  lines.erase(lines.begin());
  return lines;
}

absl::Status LineError(absl::string_view path, int line, absl::string_view message) {
  return absl::InvalidArgumentError(absl::StrCat(path, ":", line, ": ", message));
}

absl::StatusOr<int64_t> ParseInt64(absl::string_view field_name, absl::string_view text) {
  int64_t value = 0;
  if (!absl::SimpleAtoi(absl::StripAsciiWhitespace(text), &value)) {
    return absl::InvalidArgumentError(
        absl::StrCat(field_name, ": not an integer: '", text, "'"));
  }
  return value;
}

absl::StatusOr<double> ParseDouble(absl::string_view field_name, absl::string_view text) {
  double value = 0;
  if (!absl::SimpleAtod(absl::StripAsciiWhitespace(text), &value)) {
    return absl::InvalidArgumentError(absl::StrCat(field_name, ": not a number: '", text, "'"));
  }
  return value;
}

std::string FormatDouble(double value) {
  // 24 characters hold the longest shortest form, "-2.2250738585072014e-308".
  char buffer[32];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string FormatDoubles(absl::Span<const double> values, absl::string_view separator) {
  return absl::StrJoin(values, separator, [](std::string* out, double v) { out->append(FormatDouble(v)); });
}

absl::StatusOr<int64_t> ParseSecondsAsNs(absl::string_view field_name, absl::string_view text) {
  const absl::string_view t = absl::StripAsciiWhitespace(text);
  auto bad = [&] {
    return absl::InvalidArgumentError(absl::StrCat(field_name, ": not a time in seconds: '", text, "'"));
  };
  if (t.find_first_of("eE") != absl::string_view::npos) {
    double seconds = 0;
    if (!absl::SimpleAtod(t, &seconds) || !(std::abs(seconds) < 9.2e9)) return bad();
    return static_cast<int64_t>(std::llround(seconds * 1e9));
  }
  absl::string_view digits = t;
  bool negative = false;
  if (!digits.empty() && (digits.front() == '-' || digits.front() == '+')) {
    negative = digits.front() == '-';
    digits.remove_prefix(1);
  }
  const size_t dot = digits.find('.');
  const absl::string_view whole = digits.substr(0, dot);
  absl::string_view fraction =
      dot == absl::string_view::npos ? absl::string_view() : digits.substr(dot + 1);
  if (whole.empty() && fraction.empty()) return bad();
  if (fraction.size() > 9 || whole.size() > 10) return bad();
  int64_t seconds = 0, nanos = 0;
  for (const char c : whole) {  // digits only: SimpleAtoi would take "+5" and " 5"
    if (c < '0' || c > '9') return bad();
    seconds = seconds * 10 + (c - '0');
  }
  if (seconds > 9'000'000'000) return bad();
  for (size_t i = 0; i < 9; ++i) {
    const char c = i < fraction.size() ? fraction[i] : '0';
    if (c < '0' || c > '9') return bad();
    nanos = nanos * 10 + (c - '0');
  }
  const int64_t ns = seconds * 1'000'000'000 + nanos;
  return negative ? -ns : ns;
}

std::string FormatNsAsSeconds(int64_t t_ns) {
  const bool negative = t_ns < 0;
  const uint64_t magnitude = negative ? 0 - static_cast<uint64_t>(t_ns) : static_cast<uint64_t>(t_ns);
  return absl::StrFormat("%s%d.%09d", negative ? "-" : "", magnitude / 1'000'000'000,
                         magnitude % 1'000'000'000);
}

}  // namespace uavtrack::io
