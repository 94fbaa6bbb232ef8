#include "lib/rosbag/topic_roles.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "lib/core/status_macros.h"

namespace uavtrack::rosbag {
namespace {

bool Contains(const std::vector<size_t>& v, size_t x) { return std::find(v.begin(), v.end(), x) != v.end(); }

std::vector<size_t> Without(std::vector<size_t> v, const std::vector<size_t>& drop) {
  v.erase(std::remove_if(v.begin(), v.end(), [&](size_t x) { return Contains(drop, x); }), v.end());
  return v;
}

// The topic named `name`, checked to be one of `allowed`.
absl::StatusOr<size_t> NamedTopic(const MessageStore& store, const std::string& name, const std::string& flag,
                                  const std::vector<size_t>& allowed, const char* role) {
  const std::vector<Topic>& topics = store.topics();
  for (size_t i = 0; i < topics.size(); ++i) {
    if (topics[i].name != name) continue;
    if (!Contains(allowed, i)) {
      return absl::InvalidArgumentError(absl::StrCat(store.path(), ": ", flag, " ", name, " is a ", topics[i].type,
                                                     " topic, not ", role));
    }
    return i;
  }
  std::vector<size_t> all(topics.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  return absl::NotFoundError(absl::StrCat(store.path(), ": ", flag, " ", name, ": no such topic; the recording has ",
                                          all.empty() ? "no topics" : ListTopics(topics, all)));
}

bool HasMovingTf(const MessageStore& store, const std::vector<size_t>& tf) {
  return std::any_of(tf.begin(), tf.end(), [&](size_t i) { return !IsStaticTf(store.topics()[i]); });
}

// The one candidate, or an error that lists them.
absl::StatusOr<size_t> OneOf(const MessageStore& store, const std::vector<size_t>& candidates, const char* role,
                             const char* flag) {
  if (candidates.size() == 1) return candidates.front();
  return absl::InvalidArgumentError(absl::StrCat(store.path(), ": several ", role, " topics: ",
                                                 ListTopics(store.topics(), candidates), "; choose one with ", flag));
}

absl::StatusOr<size_t> ChoosePoints(const MessageStore& store, const TopicCandidates& c, const TopicChoice& choice) {
  if (!choice.points_topic.empty()) {
    return NamedTopic(store, choice.points_topic, "--points_topic", c.points,
                      "points (sensor_msgs/PointCloud2 or a Livox CustomMsg)");
  }
  if (c.points.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(store.path(),
                                                   ": no points topic (sensor_msgs/PointCloud2 or a Livox "
                                                   "CustomMsg) among its ",
                                                   store.topics().size(), " topics"));
  }
  return OneOf(store, c.points, "points", "--points_topic");
}

absl::Status ChoosePose(const MessageStore& store, const TopicCandidates& c, const TopicChoice& choice,
                        const std::vector<size_t>& named_truth, ChosenTopics& out) {
  std::vector<size_t> pose_like = c.odometry;
  pose_like.insert(pose_like.end(), c.stamped_poses.begin(), c.stamped_poses.end());
  pose_like.insert(pose_like.end(), c.tf.begin(), c.tf.end());
  std::optional<size_t> one;
  if (!choice.pose_topic.empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(one, NamedTopic(store, choice.pose_topic, "--pose_topic", pose_like,
                                              "a pose (Odometry, PoseStamped, TransformStamped or tf)"));
  } else if (const std::vector<size_t> odometry = Without(c.odometry, named_truth); !odometry.empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(one, OneOf(store, odometry, "odometry", "--pose_topic"));
  } else if (HasMovingTf(store, c.tf)) {
    // tf before stamped poses: a recording with a moving tf tree has the
    // sensor's pose in it, and its PoseStamped topics are mostly motion
    // capture. /tf_static alone moves nothing: it cannot be a pose.
  } else if (const std::vector<size_t> stamped = Without(c.stamped_poses, named_truth); !stamped.empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(one, OneOf(store, stamped, "pose", "--pose_topic (and --truth_topics)"));
  } else {
    return absl::InvalidArgumentError(absl::StrCat(
        store.path(), ": no pose topic (Odometry, PoseStamped, TransformStamped or tf): give --pose_topic or, "
                      "for a static sensor, --fixed_pose \"x y z qx qy qz qw\""));
  }
  if (one && !Contains(c.tf, *one)) {
    out.pose = {*one};
    return absl::OkStatus();
  }
  // tf: every tf topic, so that the static transforms (/tf_static) join
  // the moving ones on the way from the root frame to the sensor.
  out.pose = c.tf;
  out.pose_from_tf = true;
  return absl::OkStatus();
}

absl::Status ChooseTruth(const MessageStore& store, const TopicCandidates& c, const TopicChoice& choice,
                         ChosenTopics& out) {
  std::vector<size_t> truth_like = c.stamped_poses;
  truth_like.insert(truth_like.end(), c.odometry.begin(), c.odometry.end());
  for (const std::string& name : choice.truth_topics) {
    UAVTRACK_ASSIGN_OR_RETURN(const size_t i, NamedTopic(store, name, "--truth_topics", truth_like,
                                                         "a pose (PoseStamped, Odometry or TransformStamped)"));
    if (Contains(out.pose, i)) {
      return absl::InvalidArgumentError(
          absl::StrCat(store.path(), ": ", name, " is both the sensor's pose and a target's ground truth"));
    }
    out.truth.push_back(i);
  }
  if (!choice.truth_topics.empty()) return absl::OkStatus();
  const std::vector<size_t> rest = Without(c.stamped_poses, out.pose);
  if (rest.size() == 1) {
    out.truth = rest;
  } else if (rest.size() > 1) {
    out.notes.push_back(absl::StrCat("ground truth not read: several candidate topics, ",
                                     ListTopics(store.topics(), rest), "; name them with --truth_topics"));
  }
  return absl::OkStatus();
}

}  // namespace

bool IsStaticTf(const Topic& topic) {
  return topic.name.size() >= 9 && topic.name.compare(topic.name.size() - 9, 9, "tf_static") == 0;
}

TopicCandidates FindCandidates(const std::vector<Topic>& topics) {
  TopicCandidates c;
  for (size_t i = 0; i < topics.size(); ++i) {
    // A topic advertised but never published (ROS 2 bags list them) can
    // play no role.
    if (topics[i].message_count == 0) continue;
    switch (rosmsg::KindOfType(topics[i].type)) {
      case rosmsg::MessageKind::kPointCloud2:
      case rosmsg::MessageKind::kLivoxCustomMsg:
        c.points.push_back(i);
        break;
      case rosmsg::MessageKind::kOdometry:
        c.odometry.push_back(i);
        break;
      case rosmsg::MessageKind::kPoseStamped:
      case rosmsg::MessageKind::kPoseWithCovarianceStamped:
      case rosmsg::MessageKind::kTransformStamped:
        c.stamped_poses.push_back(i);
        break;
      case rosmsg::MessageKind::kTfMessage:
        c.tf.push_back(i);
        break;
      case rosmsg::MessageKind::kOther:
        break;
    }
  }
  return c;
}

absl::StatusOr<ChosenTopics> ChooseTopics(const MessageStore& store, const TopicChoice& choice, bool fixed_pose) {
  const TopicCandidates c = FindCandidates(store.topics());
  ChosenTopics out;
  UAVTRACK_ASSIGN_OR_RETURN(out.points, ChoosePoints(store, c, choice));
  std::vector<size_t> named_truth;
  for (const std::string& name : choice.truth_topics) {
    for (size_t i = 0; i < store.topics().size(); ++i) {
      if (store.topics()[i].name == name) named_truth.push_back(i);
    }
  }
  if (fixed_pose && !choice.pose_topic.empty()) {
    return absl::InvalidArgumentError("--pose_topic and --fixed_pose: give one (a topic, or one pose for a static sensor)");
  }
  if (!fixed_pose) UAVTRACK_RETURN_IF_ERROR(ChoosePose(store, c, choice, named_truth, out));
  UAVTRACK_RETURN_IF_ERROR(ChooseTruth(store, c, choice, out));
  return out;
}

std::string ListTopics(const std::vector<Topic>& topics, const std::vector<size_t>& indices) {
  std::vector<std::string> parts;
  parts.reserve(indices.size());
  for (size_t i : indices) parts.push_back(absl::StrCat(topics[i].name, " (", topics[i].type, ")"));
  return absl::StrJoin(parts, ", ");
}

}  // namespace uavtrack::rosbag
