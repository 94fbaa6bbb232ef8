#include "lib/io/tum_file.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/double_bits.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::io {
namespace {

using ::testing::HasSubstr;
using testing_util::StatusIs;
using testing_util::WriteTempFile;

TEST(TumFileTest, RoundTrips) {
  std::vector<StampedPose> poses(3);
  for (int i = 0; i < 3; ++i) {
    poses[i].t_ns = 1700000000000000000 + i * 100'000'001;
    poses[i].pose.position = {1.25 * i, -3.5, 14.0 + 1e-6 * i};
    poses[i].pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 2, 3).normalized()));
  }
  const std::string path = testing_util::MakeTempDir() + "/p.txt";
  ASSERT_TRUE(WriteTumFile(path, poses).ok());
  auto back = ReadTumFile(path);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ((*back)[i].t_ns, poses[i].t_ns);
    EXPECT_NEAR(((*back)[i].pose.position - poses[i].pose.position).norm(), 0, 1e-9);
    EXPECT_NEAR((*back)[i].pose.orientation.angularDistance(poses[i].pose.orientation), 0, 1e-8);
  }
}

TEST(TumFileTest, ReadsCommentsAndTabs) {
  auto p = ReadTumFile(WriteTempFile("poses.txt", "# header\n0.5\t1 2 3  0 0 0 1\n\n1.0 1 2 3 0 0 0.7071068 0.7071068\n"));
  ASSERT_TRUE(p.ok()) << p.status();
  ASSERT_EQ(p->size(), 2u);
  EXPECT_EQ((*p)[0].t_ns, 500000000);
  EXPECT_NEAR((*p)[1].pose.orientation.z(), std::sqrt(0.5), 1e-7);
}

TEST(TumFileTest, ErrorsNameFileAndLine) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"0 1 2 3 0 0 0\n", ":1: expected 8 fields"},
      {"0 1 2 3 0 0 0 1\n1 1 2 x 0 0 0 1\n", ":2: tz: not a number: 'x'"},
      {"0 1 2 3 0 0 0 2\n", ":1: pose quaternion is not unit"},
      {"0 1 2 3 0 0 0 1\n# c\n0 1 2 3 0 0 0 1\n", ":3: time 0 s is not after"},
      {"0 nan 2 3 0 0 0 1\n", ":1: pose position is not finite"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteTempFile("poses.txt", c.text);
    auto p = ReadTumFile(path);
    EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument) << c.text;
    EXPECT_THAT(p.status().message(), HasSubstr(path + c.message)) << c.text;
  }
  EXPECT_EQ(ReadTumFile("/nonexistent/poses.txt").status().code(), absl::StatusCode::kNotFound);
}

// Positions read back to the last bit. The quaternion is read back within
// rounding only: the reader normalises it (ValidatePose).
TEST(TumFileTest, PositionsRoundTripEveryBit) {
  using testing_util::Bits;
  const std::vector<double> v = testing_util::AwkwardDoubles(3000, 5);
  std::vector<StampedPose> poses;
  for (size_t i = 0; i + 3 <= v.size(); i += 3) {
    StampedPose p;
    p.t_ns = 1700000000000000000 + static_cast<int64_t>(i);
    p.pose.position = {v[i], v[i + 1], v[i + 2]};
    p.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1e-3 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    poses.push_back(p);
  }
  const std::string path = testing_util::MakeTempDir() + "/p.txt";
  ASSERT_TRUE(WriteTumFile(path, poses).ok());
  auto back = ReadTumFile(path);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), poses.size());
  for (size_t r = 0; r < poses.size(); ++r) {
    EXPECT_EQ((*back)[r].t_ns, poses[r].t_ns);
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(Bits((*back)[r].pose.position[k]), Bits(poses[r].pose.position[k])) << "row " << r;
    }
    EXPECT_LT((*back)[r].pose.orientation.angularDistance(poses[r].pose.orientation), 1e-12) << "row " << r;
  }
}

// --fixed_pose's text: TUM's order, w last. "0 0 0 0 0 0 1" is the identity;
// read w first, "1 0 0 0" would be a half turn about x.
TEST(TumFileTest, ParseTumPoseTakesTheQuaternionWLast) {
  absl::StatusOr<Pose> identity = ParseTumPose("1.5 -2 10 0 0 0 1");
  ASSERT_TRUE(identity.ok()) << identity.status();
  EXPECT_EQ(identity->position, Eigen::Vector3d(1.5, -2, 10));
  EXPECT_EQ(identity->orientation.w(), 1.0);
  EXPECT_EQ(identity->orientation.vec(), Eigen::Vector3d::Zero());
  absl::StatusOr<Pose> roll = ParseTumPose("0,0,0, 1,0,0,0");  // commas too: x = 1, w = 0
  ASSERT_TRUE(roll.ok()) << roll.status();
  EXPECT_EQ(roll->orientation.x(), 1.0);
  EXPECT_EQ(roll->orientation.w(), 0.0);
  EXPECT_THAT(ParseTumPose("0 0 0 0 0 1").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "expected 7 numbers \"x y z qx qy qz qw\""));
  EXPECT_THAT(ParseTumPose("0 0 0 0 0 0 one").status(), StatusIs(absl::StatusCode::kInvalidArgument, "qw"));
  EXPECT_THAT(ParseTumPose("0 0 0 0 0 0 2").status(), StatusIs(absl::StatusCode::kInvalidArgument, "unit"));
}

}  // namespace
}  // namespace uavtrack::io
