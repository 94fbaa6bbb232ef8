#include "lib/rosbag/tf_tree.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::rosbag {
namespace {

using testing_util::IsOk;
using testing_util::StatusIs;

rosmsg::StampedTransform Link(int64_t t_ns, const char* parent, const char* child, Eigen::Vector3d position,
                              double yaw) {
  rosmsg::StampedTransform t;
  t.t_ns = t_ns;
  t.frame_id = parent;
  t.child_frame_id = child;
  t.pose.position = position;
  t.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return t;
}

TEST(TfTreeTest, ChainsAMovingBaseAndAStaticMount) {
  TfTree tree;
  // map -> base_link moves 1 m along x per second, turned 90 degrees;
  // base_link -> livox_frame is the mount, 0.5 m ahead and 0.2 m up.
  tree.Add(Link(0, "map", "base_link", {0, 0, 0}, M_PI / 2), false);
  tree.Add(Link(400'000'000, "map", "base_link", {0.4, 0, 0}, M_PI / 2), false);
  tree.Add(Link(0, "base_link", "livox_frame", {0.5, 0, 0.2}, 0), true);
  ASSERT_THAT(tree.Finish(), IsOk());
  const absl::StatusOr<Pose> pose = tree.PoseInRoot("livox_frame", 200'000'000);
  ASSERT_THAT(pose, IsOk());
  // Base at (0.2, 0, 0) facing +y: the mount's 0.5 m ahead lands on +y.
  EXPECT_TRUE(pose->position.isApprox(Eigen::Vector3d(0.2, 0.5, 0.2), 1e-12));
  EXPECT_NEAR(pose->orientation.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-12);
  EXPECT_EQ(tree.RootOf("livox_frame"), "map");
}

TEST(TfTreeTest, LeadingSlashesAreOneFrameAndARootIsWhereItIs) {
  TfTree tree;
  tree.Add(Link(0, "/map", "/base_link", {1, 2, 3}, 0), true);
  ASSERT_THAT(tree.Finish(), IsOk());
  const absl::StatusOr<Pose> base = tree.PoseInRoot("base_link", 0);
  ASSERT_THAT(base, IsOk());
  EXPECT_EQ(base->position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(tree.RootOf("/base_link"), "map");
  // A cloud registered in the root frame needs no transform.
  const absl::StatusOr<Pose> root = tree.PoseInRoot("map", 0);
  ASSERT_THAT(root, IsOk());
  EXPECT_EQ(root->position, Eigen::Vector3d::Zero());
}

TEST(TfTreeTest, NamesTheFrameOrTheLinkThatHasNoPose) {
  TfTree tree;
  tree.Add(Link(0, "map", "base_link", {0, 0, 0}, 0), false);
  tree.Add(Link(100'000'000, "map", "base_link", {0, 0, 0}, 0), false);
  ASSERT_THAT(tree.Finish(), IsOk());
  EXPECT_THAT(tree.PoseInRoot("livox_frame", 0), StatusIs(absl::StatusCode::kNotFound, "livox_frame"));
  EXPECT_THAT(tree.PoseInRoot("base_link", 10'000'000'000),
              StatusIs(absl::StatusCode::kOutOfRange, "tf map -> base_link"));
}

TEST(TfTreeTest, ACycleIsAnError) {
  TfTree tree;
  tree.Add(Link(0, "a", "b", {1, 0, 0}, 0), false);
  tree.Add(Link(0, "a", "b", {9, 9, 9}, 0), false);
  tree.Add(Link(0, "b", "a", {0, 0, 0}, 0), true);
  ASSERT_THAT(tree.Finish(), IsOk());
  EXPECT_THAT(tree.PoseInRoot("b", 0), StatusIs(absl::StatusCode::kInvalidArgument, "cycle"));
}

TEST(TrajectoryFromStampedTest, SortsByStampAndDropsRepeats) {
  std::vector<StampedPose> samples(3);
  samples[0].t_ns = 20;
  samples[1].t_ns = 10;
  samples[2].t_ns = 20;
  samples[2].pose.position.x() = 5;
  const absl::StatusOr<Trajectory> trajectory = TrajectoryFromStamped(samples);
  ASSERT_THAT(trajectory, IsOk());
  ASSERT_EQ(trajectory->poses().size(), 2u);
  EXPECT_EQ(trajectory->poses()[0].t_ns, 10);
  EXPECT_EQ(trajectory->poses()[1].pose.position.x(), 0);
}

}  // namespace
}  // namespace uavtrack::rosbag
