#include "lib/livox/pose_source.h"

#include <cmath>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/tum_file.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::livox {
namespace {

Pose At(double x, double yaw = 0.0) {
  Pose p;
  p.position = Eigen::Vector3d(x, 0, 2);
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

TEST(PoseSourceTest, ParsesThePoseFlag) {
  absl::StatusOr<Pose> p = ParsePoseFlag("1,2,3, 0,0,0,1");
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(p->orientation.z(), 1.0);  // w first: qw=0, qz=1
  EXPECT_FALSE(ParsePoseFlag("1,2,3").ok());
  EXPECT_FALSE(ParsePoseFlag("1,2,3,1,0,0,x").ok());
  EXPECT_FALSE(ParsePoseFlag("1,2,3,2,0,0,0").ok());  // not unit
}

TEST(PoseSourceTest, ParsesFeedLines) {
  for (const QuaternionOrder order : {QuaternionOrder::kWLast, QuaternionOrder::kWFirst}) {
    absl::StatusOr<StampedPose> p = ParsePoseLine("  1500000000 1.5 -2 3\t1 0 0 0\r", order);
    ASSERT_TRUE(p.ok()) << p.status();
    EXPECT_EQ(p->t_ns, 1'500'000'000);
    EXPECT_EQ(p->pose.position, Eigen::Vector3d(1.5, -2, 3));
    EXPECT_EQ(ParsePoseLine("# comment", order).status().code(), absl::StatusCode::kNotFound);
    EXPECT_EQ(ParsePoseLine("", order).status().code(), absl::StatusCode::kNotFound);
    EXPECT_EQ(ParsePoseLine("1.5 0 0 0 1 0 0 0", order).status().code(), absl::StatusCode::kInvalidArgument);  // t
    EXPECT_EQ(ParsePoseLine("1 0 0 0 1 0 0", order).status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(ParsePoseLine("1 0 0 nan 1 0 0 0", order).status().code(), absl::StatusCode::kInvalidArgument);
  }
}

// The same rotation, a quarter turn about z, in both orders; and "1 0 0 0"
// is the identity only w first (w last it is a half turn about x).
TEST(PoseSourceTest, FeedLinesReadTheQuaternionInTheGivenOrder) {
  const std::string w_last = "7 0 0 0 0 0 0.7071067811865476 0.7071067811865476";
  const std::string w_first = "7 0 0 0 0.7071067811865476 0 0 0.7071067811865476";
  const Eigen::Quaterniond quarter(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(ParsePoseLine(w_last, QuaternionOrder::kWLast)->pose.orientation.isApprox(quarter, 1e-15));
  EXPECT_TRUE(ParsePoseLine(w_first, QuaternionOrder::kWFirst)->pose.orientation.isApprox(quarter, 1e-15));
  const Eigen::Quaterniond one_first = ParsePoseLine("7 0 0 0 1 0 0 0", QuaternionOrder::kWFirst)->pose.orientation;
  const Eigen::Quaterniond one_last = ParsePoseLine("7 0 0 0 1 0 0 0", QuaternionOrder::kWLast)->pose.orientation;
  EXPECT_EQ(one_first.w(), 1.0);
  EXPECT_EQ(one_last.x(), 1.0);
  EXPECT_EQ(one_last.w(), 0.0);
  EXPECT_THAT(std::string(ParsePoseLine("7 0 0", QuaternionOrder::kWLast).status().message()),
              ::testing::HasSubstr("t_ns x y z qx qy qz qw"));
}

TEST(PoseSourceTest, FixedIsFixed) {
  std::unique_ptr<PoseSource> s = MakeFixedPoseSource(At(4));
  EXPECT_EQ(s->At(-5)->position, At(4).position);
  EXPECT_EQ(s->At(1'000'000'000'000)->position, At(4).position);
}

TEST(PoseSourceTest, TumFileIsInterpolated) {
  const std::string path = testing_util::MakeTempDir() + "/poses.txt";
  ASSERT_TRUE(io::WriteTumFile(path, {{1'000'000'000, At(0)}, {1'400'000'000, At(10, 1.0)}}).ok());
  absl::StatusOr<std::unique_ptr<PoseSource>> s = MakeTumPoseSource(path);
  ASSERT_TRUE(s.ok()) << s.status();
  absl::StatusOr<Pose> mid = (*s)->At(1'100'000'000);
  ASSERT_TRUE(mid.ok());
  EXPECT_NEAR(mid->position.x(), 2.5, 1e-9);
  EXPECT_NEAR(Eigen::AngleAxisd(mid->orientation).angle(), 0.25, 1e-6);
  EXPECT_EQ((*s)->At(5'000'000'000).status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_FALSE(MakeTumPoseSource(path + ".missing").ok());
}

TEST(PoseSourceTest, LiveFeedInterpolatesHoldsTheNewestAndRefusesStalePoses) {
  LivePoseFeed feed(QuaternionOrder::kWFirst, /*max_gap_ns=*/500'000'000, /*capacity=*/3);
  EXPECT_EQ(feed.At(0).status().code(), absl::StatusCode::kUnavailable);
  feed.AddDatagram("1000000000 0 0 2 1 0 0 0\n# comment\n\n1400000000 10 0 2 1 0 0 0\n");
  EXPECT_EQ(feed.accepted(), 2);
  EXPECT_NEAR(feed.At(1'200'000'000)->position.x(), 5.0, 1e-9);
  // The feed lags: a scan just after the newest pose gets it ...
  EXPECT_EQ(feed.At(1'800'000'000)->position.x(), 10.0);
  // ... but not after a stall.
  EXPECT_EQ(feed.At(2'000'000'000).status().code(), absl::StatusCode::kUnavailable);
  // Older than the newest, malformed: refused, counted.
  feed.AddDatagram("1300000000 0 0 0 1 0 0 0\nbad line\n3000000000 0 0 0 1 0 0\n");
  EXPECT_EQ(feed.rejected(), 3);
  // Capacity 3: the oldest goes.
  ASSERT_TRUE(feed.Add({1'800'000'000, At(20)}).ok());
  ASSERT_TRUE(feed.Add({2'200'000'000, At(30)}).ok());
  EXPECT_EQ(feed.At(1'200'000'000).status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_NEAR(feed.At(2'000'000'000)->position.x(), 25.0, 1e-9);
}

TEST(PoseSourceTest, UdpFeedOverLoopback) {
  absl::StatusOr<std::unique_ptr<UdpPoseReceiver>> receiver = UdpPoseReceiver::Start("127.0.0.1:0", QuaternionOrder::kWLast);
  ASSERT_TRUE(receiver.ok()) << receiver.status();
  absl::StatusOr<UdpSocket> sender = UdpSocket::Bind("127.0.0.1:0");
  ASSERT_TRUE(sender.ok());
  absl::StatusOr<sockaddr_in> to = ParseHostPort("127.0.0.1:" + std::to_string((*receiver)->port()));
  ASSERT_TRUE(to.ok());
  const std::string text = "1000000000 1 2 3 0 0 0 1\n";
  ASSERT_TRUE(sender->SendTo(absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(text.data()), text.size()), *to).ok());
  // The timeout is a hang guard only.
  ASSERT_TRUE((*receiver)->WaitForDatagrams(1, std::chrono::seconds(30)));
  absl::StatusOr<Pose> p = (*receiver)->At(1'000'000'000);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(p->orientation.w(), 1.0);
}

}  // namespace
}  // namespace uavtrack::livox
