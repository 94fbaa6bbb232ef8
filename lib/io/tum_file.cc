#include "lib/io/tum_file.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/types/span.h"
#include "lib/core/status_macros.h"
#include "lib/io/text_file.h"

namespace uavtrack::io {
namespace {

constexpr const char* kFieldNames[] = {"t_s", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};

}  // namespace

absl::StatusOr<Pose> PoseFromTumFields(absl::Span<const absl::string_view> fields) {
  if (fields.size() != 7) return absl::InvalidArgumentError(absl::StrCat("expected 7 pose fields, got ", fields.size()));
  double v[7];
  for (int i = 0; i < 7; ++i) {
    absl::StatusOr<double> d = ParseDouble(kFieldNames[i + 1], fields[i]);
    if (!d.ok()) return d.status();
    v[i] = *d;
  }
  Pose pose;
  pose.position = Eigen::Vector3d(v[0], v[1], v[2]);
  pose.orientation = Eigen::Quaterniond(v[6], v[3], v[4], v[5]);  // (w, x, y, z)
  // Checked, not normalised: core/pose.h says where that happens.
  UAVTRACK_RETURN_IF_ERROR(CheckPose(pose));
  return pose;
}

absl::StatusOr<std::vector<StampedPose>> ReadTumFile(const std::string& path) {
  absl::StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  std::vector<StampedPose> poses;
  for (const TextLine& line : DataLines(*text)) {
    const std::vector<absl::string_view> fields =
        absl::StrSplit(line.text, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (fields.size() != 8) {
      return LineError(path, line.number,
                       absl::StrCat("expected 8 fields (t_s tx ty tz qx qy qz qw), got ", fields.size()));
    }
    StampedPose p;
    absl::StatusOr<int64_t> t = ParseSecondsAsNs(kFieldNames[0], fields[0]);
    if (!t.ok()) return LineError(path, line.number, t.status().message());
    p.t_ns = *t;
    absl::StatusOr<Pose> pose = PoseFromTumFields(absl::MakeConstSpan(fields).subspan(1));
    if (!pose.ok()) return LineError(path, line.number, pose.status().message());
    p.pose = *pose;
    if (!poses.empty() && p.t_ns <= poses.back().t_ns) {
      return LineError(path, line.number,
                       absl::StrCat("time ", fields[0], " s is not after the previous pose's"));
    }
    poses.push_back(p);
  }
  return poses;
}

absl::StatusOr<Pose> ParseTumPose(absl::string_view text) {
  const std::vector<absl::string_view> fields = absl::StrSplit(text, absl::ByAnyChar(" \t,"), absl::SkipEmpty());
  if (fields.size() != 7) {
    return absl::InvalidArgumentError(absl::StrCat("pose \"", text, "\": expected 7 numbers \"x y z qx qy qz qw\" ",
                                                   "(the quaternion w last, as in TUM files), got ", fields.size()));
  }
  absl::StatusOr<Pose> pose = PoseFromTumFields(fields);
  if (!pose.ok()) return absl::InvalidArgumentError(absl::StrCat("pose \"", text, "\": ", pose.status().message()));
  return pose;
}

std::string FormatTumLine(const StampedPose& p) {
  const Eigen::Vector3d& t = p.pose.position;
  const Eigen::Quaterniond& q = p.pose.orientation;
  return absl::StrCat(FormatNsAsSeconds(p.t_ns), " ",
                      FormatDoubles({t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}, " "));
}

absl::Status WriteTumFile(const std::string& path, const std::vector<StampedPose>& poses) {
  std::string text = "# t_s tx ty tz qx qy qz qw (pose of the sensor frame L in G)\n";
  for (const StampedPose& p : poses) absl::StrAppend(&text, FormatTumLine(p), "\n");
  return WriteTextFileAtomically(path, text);
}

}  // namespace uavtrack::io
