// The transforms of a tf tree over time (tf2_msgs/TFMessage on /tf and
// /tf_static), asked for one frame's pose in the tree's root: the pose of
// the LiDAR's frame in the world, when a recording carries its pose as tf.
// Each parent -> child link is a trajectory of its own, interpolated at the
// query time (Trajectory::At, so a link silent for longer than its gap
// limit gives no pose); a static link holds at every time.
#ifndef UAVTRACK_ROSBAG_TF_TREE_H_
#define UAVTRACK_ROSBAG_TF_TREE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/string_view.h"
#include "absl/status/statusor.h"
#include "lib/core/pose.h"
#include "lib/core/trajectory.h"
#include "lib/rosmsg/decode.h"

namespace uavtrack::rosbag {

// Poses as a recording's messages give them (in log-time order, which need
// not be stamp order, with repeats) as a Trajectory: sorted by stamp, the
// first of repeated stamps kept (the same instant published twice).
absl::StatusOr<Trajectory> TrajectoryFromStamped(std::vector<StampedPose> samples);

// A frame id as tf2 compares it: without leading slashes (tf1-era bags
// write "/base_link" where their clouds say "base_link").
std::string TfFrameName(absl::string_view frame);

class TfTree {
 public:
  // Adds one transform; `is_static` for /tf_static (the last one given for a
  // child wins). A child keeps the parent it was first given: tf allows one.
  void Add(const rosmsg::StampedTransform& transform, bool is_static);
  // Builds the links' trajectories; InvalidArgument naming the child frame
  // when its poses are not valid.
  absl::Status Finish();

  // `frame` in the root of its tree at t_ns: the links from the root down,
  // composed; identity for a root. NotFound when no transform names
  // `frame`;
  // OutOfRange naming the link that has no pose at t_ns.
  absl::StatusOr<Pose> PoseInRoot(const std::string& frame, int64_t t_ns) const;
  // The root above `frame` (`frame` itself when nothing is its parent).
  std::string RootOf(const std::string& frame) const;

 private:
  struct Link {
    std::string parent;
    bool is_static = false;
    Pose static_pose;
    std::vector<StampedPose> samples;
    Trajectory trajectory = *Trajectory::Create({});
  };
  absl::flat_hash_map<std::string, Link> links_;  // by child frame
  absl::flat_hash_set<std::string> parents_;      // every frame that is a parent
};

}  // namespace uavtrack::rosbag

#endif  // UAVTRACK_ROSBAG_TF_TREE_H_
