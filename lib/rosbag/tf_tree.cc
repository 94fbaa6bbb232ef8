#include "lib/rosbag/tf_tree.h"

#include <algorithm>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"

namespace uavtrack::rosbag {
namespace {

// Deeper than any real tree; stops a cycle (a -> b -> a) from looping.
constexpr int kMaxTfDepth = 64;

}  // namespace

absl::StatusOr<Trajectory> TrajectoryFromStamped(std::vector<StampedPose> samples) {
  std::stable_sort(samples.begin(), samples.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.t_ns < b.t_ns; });
  samples.erase(std::unique(samples.begin(), samples.end(),
                            [](const StampedPose& a, const StampedPose& b) { return a.t_ns == b.t_ns; }),
                samples.end());
  return Trajectory::Create(std::move(samples));
}

std::string TfFrameName(absl::string_view frame) {
  while (!frame.empty() && frame.front() == '/') frame.remove_prefix(1);
  return std::string(frame);
}

void TfTree::Add(const rosmsg::StampedTransform& transform, bool is_static) {
  const std::string child = TfFrameName(transform.child_frame_id);
  const std::string parent = TfFrameName(transform.frame_id);
  auto [it, inserted] = links_.try_emplace(child);
  Link& link = it->second;
  if (inserted) link.parent = parent;
  if (link.parent != parent) return;
  parents_.insert(parent);
  if (is_static) {
    link.is_static = true;
    link.static_pose = transform.pose;
  } else {
    link.samples.push_back({transform.t_ns, transform.pose});
  }
}

absl::Status TfTree::Finish() {
  for (auto& [child, link] : links_) {
    if (link.is_static) continue;
    absl::StatusOr<Trajectory> trajectory = TrajectoryFromStamped(std::move(link.samples));
    if (!trajectory.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("tf ", link.parent, " -> ", child, ": ", trajectory.status().message()));
    }
    link.trajectory = *std::move(trajectory);
    link.samples.clear();
  }
  return absl::OkStatus();
}

absl::StatusOr<Pose> TfTree::PoseInRoot(const std::string& frame_id, int64_t t_ns) const {
  const std::string frame = TfFrameName(frame_id);
  if (!links_.contains(frame)) {
    // A cloud already in the root frame (a registered map cloud): identity.
    if (parents_.contains(frame)) return Pose{};
    return absl::NotFoundError(absl::StrCat("tf has no transform to the frame ", frame_id));
  }
  Pose pose;  // frame in the current ancestor, identity at the start
  std::string current = frame;
  for (int depth = 0; depth < kMaxTfDepth; ++depth) {
    const auto it = links_.find(current);
    if (it == links_.end()) return pose;
    const Link& link = it->second;
    Pose link_pose = link.static_pose;
    if (!link.is_static) {
      absl::StatusOr<Pose> at = link.trajectory.At(t_ns);
      if (!at.ok()) {
        return absl::OutOfRangeError(absl::StrCat("tf ", link.parent, " -> ", current, ": ", at.status().message()));
      }
      link_pose = *at;
    }
    pose = ComposePoses(link_pose, pose);
    current = link.parent;
  }
  return absl::InvalidArgumentError(absl::StrCat("tf above ", frame, " is a cycle or deeper than ", kMaxTfDepth));
}

std::string TfTree::RootOf(const std::string& frame) const {
  std::string current = TfFrameName(frame);
  for (int depth = 0; depth < kMaxTfDepth; ++depth) {
    const auto it = links_.find(current);
    if (it == links_.end()) return current;
    current = it->second.parent;
  }
  return current;
}

}  // namespace uavtrack::rosbag
