// A recording of ROS messages (message_store.h) as a ScanLog
// (lib/io/scan_log.h), so that the tools and the replay read a ROS 1 bag, a
// ROS 2 bag or an MCAP file with the same --log as a recorded log directory.
//
// Three roles, each one topic (topic_roles.h says which topics can play it
// and how one is chosen when the caller names none):
//   points  sensor_msgs/PointCloud2 or a Livox CustomMsg: one scan each, at
//           its header stamp;
//   pose    the sensor's pose in the global frame: nav_msgs/Odometry,
//           geometry_msgs/PoseStamped / PoseWithCovarianceStamped /
//           TransformStamped, or tf (the chain of transforms from the root
//           frame to the points' frame, tf_static included); interpolated
//           at each scan's time (Trajectory::At); or one fixed pose;
//   truth   one PoseStamped-like topic per target (motion capture): target
//           i is the i-th topic, its position interpolated at each scan.
// Scans are read when a tool reaches them; opening the file reads every
// message of the three roles once, to index the scans by their stamps and to
// build the trajectories.
#ifndef UAVTRACK_ROSBAG_BAG_LOG_H_
#define UAVTRACK_ROSBAG_BAG_LOG_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "lib/core/pose.h"
#include "lib/io/scan_log.h"
#include "lib/rosbag/message_store.h"
#include "lib/rosbag/topic_roles.h"
#include "lib/rosmsg/message_schema.h"

namespace uavtrack::rosbag {

struct BagLogOptions {
  TopicChoice topics;
  // A static sensor: its pose instead of a pose topic.
  std::optional<Pose> fixed_pose;
  // The LiDAR in the pose topic's frame (a pose topic that tracks the
  // vehicle's body, not the sensor): a scan's pose is pose * extrinsic.
  std::optional<Pose> extrinsic;
  // The part of the recording to read: scans from the first scan's time plus
  // start_ns, for duration_ns (0: to the end).
  int64_t start_ns = 0;
  int64_t duration_ns = 0;
};

class BagLog final : public io::ScanLog {
 public:
  // Chooses the topics, reads the pose and truth topics and every scan's
  // stamp. Errors: a role's topic missing or ambiguous (listing the
  // candidates), no scan with a pose, a message that does not decode (naming
  // the file, the topic and the offset).
  static absl::StatusOr<std::unique_ptr<BagLog>> Open(std::unique_ptr<MessageStore> store,
                                                      const BagLogOptions& options);

  const std::string& path() const override { return store_->path(); }
  size_t size() const override { return scans_.size(); }
  int64_t TimeNs(size_t i) const override { return scans_[i].t_ns; }
  absl::StatusOr<Scan> ReadScan(size_t i) const override;
  const Pose& PoseAt(size_t i) const override { return scans_[i].pose; }
  bool has_ground_truth() const override { return !truth_topics_.empty(); }
  absl::Span<const TargetTruth> TruthAt(size_t i) const override;
  const std::vector<TargetTruth>& AllTruth() const override { return truth_; }

  const MessageStore& store() const { return *store_; }
  // The topics used; pose_topic is empty with a fixed pose.
  const std::string& points_topic() const { return points_topic_; }
  const std::string& pose_topic() const { return pose_topic_; }
  const std::vector<std::string>& truth_topics() const { return truth_topics_; }
  // The topics used, then what a user should know about the reading:
  // scans skipped for want of a pose, repeated stamps, truth candidates not
  // used. One sentence each.
  std::vector<std::string> Notes() const override;

 private:
  struct IndexedScan {
    int64_t t_ns = 0;
    MessageRef ref;
    Pose pose;
  };

  explicit BagLog(std::unique_ptr<MessageStore> store) : store_(std::move(store)) {}
  absl::Status IndexScans(const BagLogOptions& options);
  absl::Status ApplyWindow(const BagLogOptions& options);
  // The sensor's pose at a time: fixed, one topic's trajectory, or tf.
  absl::StatusOr<std::function<absl::StatusOr<Pose>(int64_t)>> PoseSource(const BagLogOptions& options);
  absl::Status AttachPoses(const BagLogOptions& options);
  absl::Status AttachTruth();

  std::unique_ptr<MessageStore> store_;
  std::optional<rosmsg::MessageSchema> points_schema_;
  size_t points_topic_index_ = 0;
  std::string points_topic_;
  std::string points_frame_;
  std::string pose_topic_;
  bool pose_from_tf_ = false;
  std::vector<size_t> pose_topic_indices_;  // the tf topics, or the one pose topic
  std::vector<std::string> truth_topics_;
  std::vector<size_t> truth_topic_indices_;
  std::vector<IndexedScan> scans_;
  std::vector<TargetTruth> truth_;
  std::vector<std::pair<size_t, size_t>> truth_range_;  // per scan, into truth_
  std::vector<std::string> notes_;

  mutable absl::Mutex buffer_mutex_;
  mutable std::vector<uint8_t> buffer_ ABSL_GUARDED_BY(buffer_mutex_);
};

}  // namespace uavtrack::rosbag

#endif  // UAVTRACK_ROSBAG_BAG_LOG_H_
