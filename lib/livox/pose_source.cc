#include "lib/livox/pose_source.h"

#include <algorithm>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/time/time.h"
#include "lib/core/status_macros.h"
#include "lib/io/tum_file.h"

namespace uavtrack::livox {
namespace {

class FixedPoseSource : public PoseSource {
 public:
  explicit FixedPoseSource(const Pose& pose) : pose_(pose) {}
  absl::StatusOr<Pose> At(int64_t) override { return pose_; }

 private:
  Pose pose_;
};

class TrajectoryPoseSource : public PoseSource {
 public:
  explicit TrajectoryPoseSource(Trajectory trajectory) : trajectory_(std::move(trajectory)) {}
  absl::StatusOr<Pose> At(int64_t t_ns) override { return trajectory_.At(t_ns); }

 private:
  Trajectory trajectory_;
};

// x y z and the quaternion w first (the deprecated --pose, --pose_udp) or
// last (TUM's order), already split: parsed as TUM's fields, w moved last.
// Checked, not normalised (sent as given: core/pose.h).
absl::StatusOr<Pose> PoseFromFields(const std::vector<absl::string_view>& f, size_t first, QuaternionOrder order) {
  std::vector<absl::string_view> tum(f.begin() + first, f.begin() + first + 7);
  if (order == QuaternionOrder::kWFirst) std::rotate(tum.begin() + 3, tum.begin() + 4, tum.end());
  absl::StatusOr<Pose> pose = io::PoseFromTumFields(tum);
  if (!pose.ok()) return absl::InvalidArgumentError(absl::StrCat("pose: ", pose.status().message()));
  return pose;
}

}  // namespace

std::unique_ptr<PoseSource> MakeFixedPoseSource(const Pose& pose) { return std::make_unique<FixedPoseSource>(pose); }

std::unique_ptr<PoseSource> MakeTrajectoryPoseSource(Trajectory trajectory) {
  return std::make_unique<TrajectoryPoseSource>(std::move(trajectory));
}

absl::StatusOr<std::unique_ptr<PoseSource>> MakeTumPoseSource(const std::string& path, int64_t max_gap_ns) {
  absl::StatusOr<std::vector<StampedPose>> poses = io::ReadTumFile(path);
  if (!poses.ok()) return poses.status();
  if (poses->empty()) return absl::InvalidArgumentError(absl::StrCat("\"", path, "\": no poses"));
  absl::StatusOr<Trajectory> trajectory = Trajectory::Create(*std::move(poses), max_gap_ns);
  if (!trajectory.ok()) return trajectory.status();
  return MakeTrajectoryPoseSource(*std::move(trajectory));
}

absl::StatusOr<Pose> ParsePoseFlag(absl::string_view text) {
  const std::vector<absl::string_view> f = absl::StrSplit(text, ',');
  if (f.size() != 7) {
    return absl::InvalidArgumentError(
        absl::StrCat("--pose \"", text, "\": expected 7 comma-separated numbers x,y,z,qw,qx,qy,qz"));
  }
  std::vector<absl::string_view> stripped;
  for (absl::string_view s : f) stripped.push_back(absl::StripAsciiWhitespace(s));
  return PoseFromFields(stripped, 0, QuaternionOrder::kWFirst);
}

absl::StatusOr<StampedPose> ParsePoseLine(absl::string_view line, QuaternionOrder order) {
  line = absl::StripAsciiWhitespace(line);
  if (line.empty() || line[0] == '#') return absl::NotFoundError("not a pose line");
  const std::vector<absl::string_view> f = absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty());
  if (f.size() != 8) {
    return absl::InvalidArgumentError(
        absl::StrCat("pose line \"", line, "\": expected 8 fields \"",
                     order == QuaternionOrder::kWFirst ? "t_ns x y z qw qx qy qz" : "t_ns x y z qx qy qz qw",
                     "\", got ", f.size()));
  }
  StampedPose out;
  if (!absl::SimpleAtoi(f[0], &out.t_ns)) {
    return absl::InvalidArgumentError(absl::StrCat("pose line: t_ns \"", f[0], "\" is not an integer"));
  }
  absl::StatusOr<Pose> pose = PoseFromFields(f, 1, order);
  if (!pose.ok()) return pose.status();
  out.pose = *pose;
  return out;
}

absl::Status LivePoseFeed::Add(const StampedPose& pose) {
  const absl::Status valid = CheckPose(pose.pose);
  absl::MutexLock lock(&mutex_);
  if (!valid.ok()) {
    ++rejected_;
    return valid;
  }
  if (!poses_.empty() && pose.t_ns <= poses_.back().t_ns) {
    ++rejected_;
    return absl::InvalidArgumentError(
        absl::StrCat("pose at ", pose.t_ns, " ns is not later than the previous at ", poses_.back().t_ns));
  }
  poses_.push_back(pose);
  if (poses_.size() > capacity_) poses_.pop_front();
  ++accepted_;
  return absl::OkStatus();
}

void LivePoseFeed::AddDatagram(absl::string_view text) {
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    absl::StatusOr<StampedPose> pose = ParsePoseLine(line, order_);
    if (absl::IsNotFound(pose.status())) continue;  // blank or comment
    if (!pose.ok()) {
      ++rejected_;
      continue;
    }
    Add(*pose).IgnoreError();  // counted by Add
  }
}

absl::StatusOr<Pose> LivePoseFeed::At(int64_t t_ns) {
  absl::MutexLock lock(&mutex_);
  if (poses_.empty()) return absl::UnavailableError("no pose received yet");
  const StampedPose& newest = poses_.back();
  if (t_ns >= newest.t_ns) {
    // Unsigned difference: t_ns - newest.t_ns may not fit int64.
    const uint64_t ahead = static_cast<uint64_t>(t_ns) - static_cast<uint64_t>(newest.t_ns);
    if (ahead > static_cast<uint64_t>(max_gap_ns_)) {
      return absl::UnavailableError(absl::StrCat("the newest pose (", newest.t_ns, " ns) is ", ahead,
                                                 " ns before the scan, more than ", max_gap_ns_));
    }
    return newest.pose;
  }
  std::vector<StampedPose> window(poses_.begin(), poses_.end());
  // A copy per scan (at most `capacity` poses, 10 Hz): simpler than
  // reimplementing Trajectory's search on a deque.
  absl::StatusOr<Trajectory> trajectory = Trajectory::Create(std::move(window), max_gap_ns_);
  if (!trajectory.ok()) return trajectory.status();
  if (t_ns < trajectory->poses().front().t_ns) {
    return absl::OutOfRangeError(absl::StrCat("scan at ", t_ns, " ns is older than the poses held"));
  }
  return trajectory->At(t_ns);
}

absl::StatusOr<std::unique_ptr<UdpPoseReceiver>> UdpPoseReceiver::Start(const std::string& address,
                                                                        QuaternionOrder order, int64_t max_gap_ns) {
  absl::StatusOr<UdpSocket> socket = UdpSocket::Bind(address);
  if (!socket.ok()) return socket.status();
  return std::unique_ptr<UdpPoseReceiver>(new UdpPoseReceiver(*std::move(socket), order, max_gap_ns));
}

UdpPoseReceiver::UdpPoseReceiver(UdpSocket socket, QuaternionOrder order, int64_t max_gap_ns)
    : socket_(std::move(socket)), port_(socket_.port()), feed_(order, max_gap_ns) {
  thread_ = std::thread([this] { Run(); });
}

UdpPoseReceiver::~UdpPoseReceiver() {
  stop_ = true;
  thread_.join();
}

void UdpPoseReceiver::Run() {
  while (!stop_) {
    // The timeout only bounds how long destruction waits.
    absl::StatusOr<std::optional<std::vector<uint8_t>>> got = socket_.Receive(100);
    if (!got.ok() || !got->has_value()) continue;
    const std::vector<uint8_t>& bytes = **got;
    feed_.AddDatagram(absl::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
    // After the poses are in: a test waiting on it sees them. Releasing
    // the mutex wakes WaitForDatagrams.
    absl::MutexLock lock(&datagrams_mutex_);
    ++datagrams_;
  }
}

int64_t UdpPoseReceiver::datagrams() const {
  absl::MutexLock lock(&datagrams_mutex_);
  return datagrams_;
}

bool UdpPoseReceiver::WaitForDatagrams(int64_t n, std::chrono::milliseconds timeout) {
  const auto taken = [this, n]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(datagrams_mutex_) { return datagrams_ >= n; };
  absl::MutexLock lock(&datagrams_mutex_);
  return datagrams_mutex_.AwaitWithTimeout(absl::Condition(&taken), absl::FromChrono(timeout));
}

}  // namespace uavtrack::livox
