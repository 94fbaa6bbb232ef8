#include "lib/io/detection_file.h"

#include <cmath>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "lib/io/text_file.h"

namespace uavtrack::io {

absl::StatusOr<std::string> FormatDetectionRow(const Detection& d) {
  if (d.sensor_id.find_first_of(",\"\r\n") != std::string::npos) {
    return absl::InvalidArgumentError(
        absl::StrCat("sensor id '", d.sensor_id, "' holds a comma, quote or line break"));
  }
  const Eigen::Vector3d& g = d.position_global;
  const Eigen::Vector3d& l = d.position_sensor;
  return absl::StrCat(d.t_ns, ",", d.sensor_id, ",", FormatDoubles({g.x(), g.y(), g.z(), l.x(), l.y(), l.z()}, ","),
                      ",", d.point_count, ",", FormatDoubles({d.extent.x(), d.extent.y(), d.extent.z(), d.range}, ","));
}

absl::Status WriteDetectionFile(const std::string& path, const std::vector<Detection>& detections) {
  std::string text = absl::StrCat(kDetectionHeader, "\n");
  for (const Detection& d : detections) {
    absl::StatusOr<std::string> row = FormatDetectionRow(d);
    if (!row.ok()) return absl::InvalidArgumentError(absl::StrCat(path, ": ", row.status().message()));
    absl::StrAppend(&text, *row, "\n");
  }
  return WriteTextFileAtomically(path, text);
}

absl::StatusOr<std::vector<Detection>> ReadDetectionFile(const std::string& path) {
  absl::StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  absl::StatusOr<std::vector<TextLine>> lines = CsvRows(path, *text, kDetectionHeader);
  if (!lines.ok()) return lines.status();
  static constexpr const char* kNames[] = {"t_ns", "sensor_id", "x", "y", "z", "x_sensor", "y_sensor",
                                           "z_sensor", "points", "extent_x", "extent_y", "extent_z", "range"};
  std::vector<Detection> out;
  for (const TextLine& line : *lines) {
    const std::vector<absl::string_view> f = absl::StrSplit(line.text, ',');
    if (f.size() != 13) return LineError(path, line.number, absl::StrCat("expected 13 fields, got ", f.size()));
    Detection d;
    absl::StatusOr<int64_t> t = ParseInt64(kNames[0], f[0]);
    if (!t.ok()) return LineError(path, line.number, t.status().message());
    d.t_ns = *t;
    d.sensor_id = std::string(f[1]);
    double v[11];
    for (int i = 0; i < 11; ++i) {
      if (i == 6) continue;  // points: an integer, below
      absl::StatusOr<double> x = ParseDouble(kNames[i + 2], f[i + 2]);
      if (!x.ok()) return LineError(path, line.number, x.status().message());
      if (!std::isfinite(*x)) return LineError(path, line.number, absl::StrCat(kNames[i + 2], ": not finite"));
      v[i] = *x;
    }
    absl::StatusOr<int64_t> points = ParseInt64("points", f[8]);
    if (!points.ok() || *points < 1 || *points > (1 << 30)) {
      return LineError(path, line.number, absl::StrCat("points: not a positive integer: '", f[8], "'"));
    }
    d.position_global = Eigen::Vector3d(v[0], v[1], v[2]);
    d.position_sensor = Eigen::Vector3d(v[3], v[4], v[5]);
    d.point_count = static_cast<int>(*points);
    d.extent = Eigen::Vector3d(v[7], v[8], v[9]);
    d.range = v[10];
    if (!out.empty() && d.t_ns < out.back().t_ns) {
      return LineError(path, line.number, absl::StrCat("t_ns ", d.t_ns, " is before the previous row's"));
    }
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace uavtrack::io
