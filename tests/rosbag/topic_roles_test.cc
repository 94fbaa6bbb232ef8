#include "lib/rosbag/topic_roles.h"

#include <initializer_list>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::rosbag {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using testing_util::IsOk;
using testing_util::StatusIs;

// Topics only: choosing reads no message.
class TopicsOnlyStore final : public MessageStore {
 public:
  TopicsOnlyStore(std::initializer_list<std::pair<std::string, std::string>> topics) {
    for (const auto& [name, type] : topics) topics_.push_back(Topic{name, type, MessageEncoding::kRos1, "", 1, 0, 0});
  }
  TopicsOnlyStore& WithoutMessages(size_t topic) {
    topics_[topic].message_count = 0;
    return *this;
  }
  const std::string& path() const override { return path_; }
  std::string_view format() const override { return "test"; }
  const std::vector<Topic>& topics() const override { return topics_; }
  absl::Status ForEachMessage(absl::Span<const size_t>, const Visitor&) const override { return absl::OkStatus(); }
  absl::Status ReadMessage(const MessageRef&, std::vector<uint8_t>&) const override { return absl::OkStatus(); }

 private:
  std::string path_ = "rec.bag";
  std::vector<Topic> topics_;
};

TopicsOnlyStore MocapBag() {
  return TopicsOnlyStore{{"/livox/lidar", "sensor_msgs/PointCloud2"},
                          {"/livox/imu", "sensor_msgs/Imu"},
                          {"/odom", "nav_msgs/Odometry"},
                          {"/uav1/pose", "geometry_msgs/PoseStamped"},
                          {"/uav2/pose", "geometry_msgs/PoseStamped"}};
}

TEST(ChooseTopicsTest, TheOnlyPointsAndOdometryTopicsNeedNoFlag) {
  const TopicsOnlyStore store{{"/livox/lidar", "sensor_msgs/msg/PointCloud2"}, {"/odom", "nav_msgs/msg/Odometry"}};
  const absl::StatusOr<ChosenTopics> chosen = ChooseTopics(store, {}, false);
  ASSERT_THAT(chosen, IsOk());
  EXPECT_EQ(chosen->points, 0u);
  EXPECT_THAT(chosen->pose, ElementsAre(1u));
  EXPECT_FALSE(chosen->pose_from_tf);
  EXPECT_THAT(chosen->truth, IsEmpty());
}

TEST(ChooseTopicsTest, SeveralTruthCandidatesAreOnlyListedInANote) {
  const absl::StatusOr<ChosenTopics> chosen = ChooseTopics(MocapBag(), {}, false);
  ASSERT_THAT(chosen, IsOk());
  EXPECT_THAT(chosen->pose, ElementsAre(2u));
  EXPECT_THAT(chosen->truth, IsEmpty());
  ASSERT_EQ(chosen->notes.size(), 1u);
  EXPECT_THAT(chosen->notes[0], HasSubstr("/uav1/pose (geometry_msgs/PoseStamped), /uav2/pose"));
  EXPECT_THAT(chosen->notes[0], HasSubstr("--truth_topics"));
}

TEST(ChooseTopicsTest, NamedTruthTopicsAreTargetsInTheirOrder) {
  TopicChoice choice;
  choice.truth_topics = {"/uav2/pose", "/uav1/pose"};
  const absl::StatusOr<ChosenTopics> chosen = ChooseTopics(MocapBag(), choice, false);
  ASSERT_THAT(chosen, IsOk());
  EXPECT_THAT(chosen->truth, ElementsAre(4u, 3u));
}

TEST(ChooseTopicsTest, ThePoseIsTheStampedPoseThatIsNotTruth) {
  const TopicsOnlyStore store{{"/points", "sensor_msgs/PointCloud2"},
                               {"/vrpn/observer/pose", "geometry_msgs/PoseStamped"},
                               {"/vrpn/uav1/pose", "geometry_msgs/PoseStamped"}};
  EXPECT_THAT(ChooseTopics(store, {}, false),
              StatusIs(absl::StatusCode::kInvalidArgument, "several pose topics: /vrpn/observer/pose"));
  TopicChoice choice;
  choice.truth_topics = {"/vrpn/uav1/pose"};
  const absl::StatusOr<ChosenTopics> chosen = ChooseTopics(store, choice, false);
  ASSERT_THAT(chosen, IsOk());
  EXPECT_THAT(chosen->pose, ElementsAre(1u));
  EXPECT_THAT(chosen->truth, ElementsAre(2u));
}

TEST(ChooseTopicsTest, TfComesBeforeStampedPosesWhichAreThenTruth) {
  const TopicsOnlyStore store{{"/points", "sensor_msgs/PointCloud2"},
                              {"/tf", "tf2_msgs/TFMessage"},
                              {"/vrpn/uav1/pose", "geometry_msgs/PoseStamped"}};
  const absl::StatusOr<ChosenTopics> chosen = ChooseTopics(store, {}, false);
  ASSERT_THAT(chosen, IsOk());
  EXPECT_TRUE(chosen->pose_from_tf);
  EXPECT_THAT(chosen->truth, ElementsAre(2u));
}

TEST(ChooseTopicsTest, TopicsWithoutMessagesPlayNoRole) {
  TopicsOnlyStore store{{"/points", "sensor_msgs/msg/PointCloud2"},
                        {"/points_filtered", "sensor_msgs/msg/PointCloud2"},
                        {"/odom", "nav_msgs/msg/Odometry"},
                        {"/slam/pose", "geometry_msgs/msg/PoseStamped"}};
  store.WithoutMessages(1).WithoutMessages(2);  // advertised, never published
  const absl::StatusOr<ChosenTopics> chosen = ChooseTopics(store, {}, false);
  ASSERT_THAT(chosen, IsOk());
  EXPECT_EQ(chosen->points, 0u);
  EXPECT_THAT(chosen->pose, ElementsAre(3u));
}

TEST(ChooseTopicsTest, StaticTfAloneIsNoPoseAndNamedTruthIsNoOdometry) {
  const TopicsOnlyStore store{{"/points", "sensor_msgs/PointCloud2"},
                              {"/tf_static", "tf2_msgs/TFMessage"},
                              {"/drone/odom", "nav_msgs/Odometry"},
                              {"/slam/pose", "geometry_msgs/PoseStamped"}};
  TopicChoice choice;
  choice.truth_topics = {"/drone/odom"};
  const absl::StatusOr<ChosenTopics> chosen = ChooseTopics(store, choice, false);
  ASSERT_THAT(chosen, IsOk());
  EXPECT_FALSE(chosen->pose_from_tf);
  EXPECT_THAT(chosen->pose, ElementsAre(3u));
  EXPECT_THAT(chosen->truth, ElementsAre(2u));
}

TEST(ChooseTopicsTest, TfIsThePoseWhenNothingElseIs) {
  const TopicsOnlyStore store{{"/points", "sensor_msgs/PointCloud2"},
                               {"/tf", "tf2_msgs/TFMessage"},
                               {"/tf_static", "tf2_msgs/TFMessage"}};
  const absl::StatusOr<ChosenTopics> chosen = ChooseTopics(store, {}, false);
  ASSERT_THAT(chosen, IsOk());
  EXPECT_TRUE(chosen->pose_from_tf);
  EXPECT_THAT(chosen->pose, ElementsAre(1u, 2u));
}

TEST(ChooseTopicsTest, AFixedPoseNeedsNoPoseTopicAndRefusesOne) {
  const TopicsOnlyStore store{{"/points", "livox_ros_driver2/CustomMsg"}};
  const absl::StatusOr<ChosenTopics> chosen = ChooseTopics(store, {}, true);
  ASSERT_THAT(chosen, IsOk());
  EXPECT_THAT(chosen->pose, IsEmpty());
  EXPECT_THAT(ChooseTopics(store, {}, false), StatusIs(absl::StatusCode::kInvalidArgument, "--fixed_pose"));
  TopicChoice choice;
  choice.pose_topic = "/odom";
  EXPECT_THAT(ChooseTopics(store, choice, true),
              StatusIs(absl::StatusCode::kInvalidArgument, "--pose_topic and --fixed_pose"));
}

TEST(ChooseTopicsTest, ErrorsNameTheFlagAndListTheCandidates) {
  const TopicsOnlyStore two{{"/a", "sensor_msgs/PointCloud2"},
                             {"/b", "livox_ros_driver/CustomMsg"},
                             {"/odom", "nav_msgs/Odometry"}};
  EXPECT_THAT(ChooseTopics(two, {}, false),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "rec.bag: several points topics: /a (sensor_msgs/PointCloud2), /b (livox_ros_driver/CustomMsg); "
                       "choose one with --points_topic"));
  TopicChoice missing;
  missing.points_topic = "/c";
  EXPECT_THAT(ChooseTopics(two, missing, false), StatusIs(absl::StatusCode::kNotFound, "--points_topic /c: no such topic"));
  TopicChoice wrong;
  wrong.points_topic = "/odom";
  EXPECT_THAT(ChooseTopics(two, wrong, false),
              StatusIs(absl::StatusCode::kInvalidArgument, "--points_topic /odom is a nav_msgs/Odometry topic"));
  TopicChoice both;
  both.points_topic = "/a";
  both.pose_topic = "/odom";
  both.truth_topics = {"/odom"};
  EXPECT_THAT(ChooseTopics(two, both, false),
              StatusIs(absl::StatusCode::kInvalidArgument, "both the sensor's pose and a target's ground truth"));
  const TopicsOnlyStore none{{"/imu", "sensor_msgs/Imu"}};
  EXPECT_THAT(ChooseTopics(none, {}, false), StatusIs(absl::StatusCode::kInvalidArgument, "no points topic"));
}

}  // namespace
}  // namespace uavtrack::rosbag
