#include "client/scan_source.h"

#include <algorithm>
#include <filesystem>
#include <utility>
#include <variant>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "lib/core/status_macros.h"
#include "lib/core/trajectory.h"
#include "lib/io/pcd_file.h"
#include "lib/io/tum_file.h"
#include "lib/input/open_log.h"

namespace uavtrack::client {
namespace {

// A log the tools read (a recorded log directory or a Mid-360 recording).
class ScanLogSource final : public ScanSource {
 public:
  explicit ScanLogSource(std::unique_ptr<io::ScanLog> log) : log_(std::move(log)) {}
  size_t size() const override { return log_->size(); }
  int64_t TimeNs(size_t i) const override { return log_->TimeNs(i); }
  absl::StatusOr<PosedScan> Read(size_t i) const override {
    UAVTRACK_ASSIGN_OR_RETURN(Scan scan, log_->ReadScan(i));
    return PosedScan{std::move(scan), log_->PoseAt(i)};
  }
  std::vector<std::string> Notes() const override { return log_->Notes(); }

 private:
  std::unique_ptr<io::ScanLog> log_;
};

struct PcdFile {
  int64_t t_ns = 0;
  std::string path;
};

// The scans of a PCD directory with their poses: interpolated in a
// trajectory, or one fixed pose (a static sensor).
class PcdDirectorySource final : public ScanSource {
 public:
  PcdDirectorySource(std::vector<PcdFile> files, std::variant<Trajectory, Pose> poses)
      : files_(std::move(files)), poses_(std::move(poses)) {}
  size_t size() const override { return files_.size(); }
  int64_t TimeNs(size_t i) const override { return files_[i].t_ns; }
  absl::StatusOr<PosedScan> Read(size_t i) const override {
    PosedScan out;
    UAVTRACK_RETURN_IF_ERROR(io::ReadPcdFile(files_[i].path, &out.scan));
    out.scan.t_ns = files_[i].t_ns;
    if (const Pose* fixed = std::get_if<Pose>(&poses_)) {
      out.pose = *fixed;
      return out;
    }
    absl::StatusOr<Pose> pose = std::get<Trajectory>(poses_).At(files_[i].t_ns);
    if (!pose.ok()) return absl::InvalidArgumentError(absl::StrCat(files_[i].path, ": ", pose.status().message()));
    out.pose = *pose;
    return out;
  }

 private:
  std::vector<PcdFile> files_;
  std::variant<Trajectory, Pose> poses_;
};

// "<t_ns>" or "<seconds>.<fraction>" (up to 9 digits) -> ns.
bool ParseTimeName(const std::string& stem, int64_t* t_ns) {
  const std::vector<std::string> parts = absl::StrSplit(stem, '.');
  if (parts.size() == 1) return absl::SimpleAtoi(parts[0], t_ns);
  if (parts.size() != 2 || parts[1].empty() || parts[1].size() > 9) return false;
  int64_t seconds = 0, fraction = 0;
  if (!absl::SimpleAtoi(parts[0], &seconds) || !absl::SimpleAtoi(parts[1], &fraction) || fraction < 0) return false;
  for (size_t k = parts[1].size(); k < 9; ++k) fraction *= 10;
  *t_ns = seconds * 1'000'000'000 + fraction;
  return true;
}

// Every "*.pcd" file of `pcd_dir` in time order; see OpenPcdDirectory.
absl::StatusOr<std::vector<PcdFile>> ListPcdFiles(const std::string& pcd_dir) {
  std::error_code error;
  std::filesystem::directory_iterator it(pcd_dir, error);
  if (error) return absl::NotFoundError(absl::StrCat(pcd_dir, ": ", error.message()));
  std::vector<PcdFile> files;
  for (const std::filesystem::directory_entry& entry : it) {
    const std::filesystem::path& path = entry.path();
    if (path.extension() != ".pcd") continue;
    PcdFile file;
    file.path = path.string();
    if (!ParseTimeName(path.stem().string(), &file.t_ns)) {
      return absl::InvalidArgumentError(
          absl::StrCat(file.path, ": the name is not a time (<t_ns>.pcd or <seconds>.<fraction>.pcd)"));
    }
    files.push_back(std::move(file));
  }
  if (files.empty()) return absl::InvalidArgumentError(absl::StrCat(pcd_dir, ": no .pcd files"));
  std::sort(files.begin(), files.end(), [](const PcdFile& a, const PcdFile& b) { return a.t_ns < b.t_ns; });
  for (size_t i = 1; i < files.size(); ++i) {
    if (files[i].t_ns == files[i - 1].t_ns) {
      return absl::InvalidArgumentError(
          absl::StrCat(files[i].path, " and ", files[i - 1].path, ": two scans at one time"));
    }
  }
  return files;
}

}  // namespace

absl::StatusOr<std::unique_ptr<ScanSource>> OpenLog(const std::string& path, const input::LogOptions& options) {
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<io::ScanLog> log, input::OpenScanLog(path, options));
  return std::unique_ptr<ScanSource>(new ScanLogSource(std::move(log)));
}

absl::StatusOr<std::unique_ptr<ScanSource>> OpenRecordedLog(const std::string& dir) {
  return OpenLog(dir, input::LogOptions{});
}

absl::StatusOr<std::unique_ptr<ScanSource>> OpenPcdDirectory(const std::string& pcd_dir, const std::string& tum_path) {
  UAVTRACK_ASSIGN_OR_RETURN(std::vector<PcdFile> files, ListPcdFiles(pcd_dir));
  if (tum_path.empty()) return absl::InvalidArgumentError(absl::StrCat(pcd_dir, ": no pose file given"));
  UAVTRACK_ASSIGN_OR_RETURN(std::vector<StampedPose> poses, io::ReadTumFile(tum_path));
  absl::StatusOr<Trajectory> trajectory = Trajectory::Create(std::move(poses));
  if (!trajectory.ok()) return absl::InvalidArgumentError(absl::StrCat(tum_path, ": ", trajectory.status().message()));
  // Every scan needs a pose: refuse now rather than halfway through.
  for (const PcdFile& file : files) {
    if (absl::Status s = trajectory->At(file.t_ns).status(); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(file.path, ": no pose in ", tum_path, ": ", s.message()));
    }
  }
  return std::unique_ptr<ScanSource>(new PcdDirectorySource(std::move(files), *std::move(trajectory)));
}

absl::StatusOr<std::unique_ptr<ScanSource>> OpenPcdDirectory(const std::string& pcd_dir, const Pose& fixed_pose) {
  UAVTRACK_RETURN_IF_ERROR(CheckPose(fixed_pose));
  UAVTRACK_ASSIGN_OR_RETURN(std::vector<PcdFile> files, ListPcdFiles(pcd_dir));
  return std::unique_ptr<ScanSource>(new PcdDirectorySource(std::move(files), fixed_pose));
}

}  // namespace uavtrack::client
