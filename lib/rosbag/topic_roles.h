// Which topic of a recording plays which role for the tools (bag_log.h):
// the scans, the sensor's pose, the targets' ground truth. A user names
// them (--points_topic, --pose_topic, --truth_topics); a role the user does
// not name is filled when the recording has one candidate for it, and an
// error lists the candidates when it has several, so that a bag with one
// LiDAR topic and one odometry topic needs no flag at all.
#ifndef UAVTRACK_ROSBAG_TOPIC_ROLES_H_
#define UAVTRACK_ROSBAG_TOPIC_ROLES_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/rosbag/message_store.h"
#include "lib/rosmsg/decode.h"

namespace uavtrack::rosbag {

// What the user named; empty: choose.
struct TopicChoice {
  std::string points_topic;
  std::string pose_topic;
  std::vector<std::string> truth_topics;
};

// The topics of each kind that can play a role, indices into the topics.
struct TopicCandidates {
  std::vector<size_t> points;         // PointCloud2, Livox CustomMsg
  std::vector<size_t> odometry;       // nav_msgs/Odometry
  std::vector<size_t> stamped_poses;  // PoseStamped, PoseWithCovarianceStamped, TransformStamped
  std::vector<size_t> tf;             // tf2_msgs/TFMessage (/tf, /tf_static)
};
TopicCandidates FindCandidates(const std::vector<Topic>& topics);

struct ChosenTopics {
  size_t points = 0;
  // The pose topic, or every tf topic when the pose comes from tf; empty
  // with a fixed pose.
  std::vector<size_t> pose;
  bool pose_from_tf = false;
  std::vector<size_t> truth;  // target i+1 is truth[i]
  std::vector<std::string> notes;
};

// The choice rules, in order: a named topic must exist and be of its
// role's kind; a topic without messages is no candidate. Points: the one
// candidate. Pose (none with `fixed_pose`): the one Odometry topic not
// named as truth; else tf, when a moving /tf is recorded; else the one
// stamped-pose topic that is not named as truth. Truth: the named topics; else the one stamped-pose topic
// that is not the pose; several are only listed in a note (a run without
// ground truth is still a run). InvalidArgument naming the recording, the
// role, the flag and the candidates.
absl::StatusOr<ChosenTopics> ChooseTopics(const MessageStore& store, const TopicChoice& choice, bool fixed_pose);

// Whether a tf topic holds static transforms (/tf_static, by its name).
bool IsStaticTf(const Topic& topic);

// "/a (sensor_msgs/msg/PointCloud2), /b (...)".
std::string ListTopics(const std::vector<Topic>& topics, const std::vector<size_t>& indices);

}  // namespace uavtrack::rosbag

#endif  // UAVTRACK_ROSBAG_TOPIC_ROLES_H_
