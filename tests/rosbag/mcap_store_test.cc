// OpenMcapStore against the MCAP files @mcap/core wrote from the fixture
// source log (tests/fixtures/ros/write_fixtures.cjs): topics, counts, the
// PointCloud2 bytes against the source PCD bodies, re-reading by ref, the
// non-ROS channels of a unit fixture and a file cut short.
#include "lib/rosbag/mcap_store.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

// A named namespace: unity builds join this binary's test files.
namespace uavtrack::rosbag::mcap_store_test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing_util::IsOk;
using testing_util::StatusIs;

const std::string kRosDir = "tests/fixtures/ros/";

std::vector<uint8_t> McapStoreTestBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::unique_ptr<MessageStore> OpenStoreOrDie(const std::string& path, std::string_view format = "MCAP") {
  absl::StatusOr<std::unique_ptr<MessageStore>> store = OpenMcapStore(path, format);
  EXPECT_THAT(store, IsOk());
  return store.ok() ? *std::move(store) : nullptr;
}

struct VisitedMessage {
  MessageRef ref;
  std::vector<uint8_t> data;
};

std::vector<VisitedMessage> VisitAll(const MessageStore& store, std::vector<size_t> topics,
                                     absl::Status* status = nullptr) {
  std::vector<VisitedMessage> out;
  const absl::Status s = store.ForEachMessage(topics, [&](const MessageRef& ref, absl::Span<const uint8_t> data) {
    out.push_back({ref, std::vector<uint8_t>(data.begin(), data.end())});
    return absl::OkStatus();
  });
  if (status != nullptr) {
    *status = s;
  } else {
    EXPECT_THAT(s, IsOk());
  }
  return out;
}

// The points of source scan `k` (its PCD body) and its time.
std::pair<uint64_t, std::vector<uint8_t>> SourceScanBody(int k) {
  const std::vector<uint8_t> pcd = McapStoreTestBytes(kRosDir + "source_log/scans/" +
                                                      absl::StrCat(std::string(6 - std::to_string(k).size(), '0'), k) +
                                                      ".pcd");
  const std::string marker = "DATA binary\n";
  const auto at = std::search(pcd.begin(), pcd.end(), marker.begin(), marker.end());
  return {1'700'000'000'000'000'000ull + uint64_t(k) * 100'000'000ull,
          std::vector<uint8_t>(at + static_cast<long>(marker.size()), pcd.end())};
}

TEST(McapStoreTest, ListsEachChannelAsATopicWithTypeEncodingDefinitionAndCounts) {
  const auto store = OpenStoreOrDie(kRosDir + "points.mcap");
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->format(), "MCAP");
  EXPECT_EQ(store->path(), kRosDir + "points.mcap");
  std::vector<std::string> names;
  for (const Topic& t : store->topics()) {
    names.push_back(t.name);
    EXPECT_EQ(t.encoding, MessageEncoding::kCdr);
    EXPECT_EQ(t.message_count, 60u) << t.name;
    EXPECT_EQ(t.first_ns, 1'700'000'000'000'000'000) << t.name;
    EXPECT_EQ(t.last_ns, 1'700'000'005'900'000'000) << t.name;
    EXPECT_TRUE(IsRosEncodedTopic(t));
  }
  EXPECT_THAT(names, ElementsAre("/livox/lidar", "/odom", "/uav1/pose", "/uav2/pose"));
  EXPECT_EQ(store->topics()[0].type, "sensor_msgs/msg/PointCloud2");
  EXPECT_THAT(store->topics()[0].definition, StartsWith("std_msgs/Header header\n"));
  EXPECT_THAT(store->topics()[1].definition, HasSubstr("MSG: geometry_msgs/PoseWithCovariance\n"));
  EXPECT_EQ(store->topics()[2].type, "geometry_msgs/msg/PoseStamped");
}

TEST(McapStoreTest, PointCloudsCarryThePcdBodiesAndReadAgainByRef) {
  const auto store = OpenStoreOrDie(kRosDir + "points.mcap");
  ASSERT_NE(store, nullptr);
  const std::vector<VisitedMessage> clouds = VisitAll(*store, {0});
  ASSERT_EQ(clouds.size(), 60u);
  for (int k : {0, 7, 59}) {
    const auto [t_ns, body] = SourceScanBody(k);
    const std::vector<uint8_t>& d = clouds[static_cast<size_t>(k)].data;
    EXPECT_EQ(clouds[static_cast<size_t>(k)].ref.log_time_ns, static_cast<int64_t>(t_ns));
    ASSERT_GT(d.size(), body.size() + 1);
    EXPECT_TRUE(std::equal(body.begin(), body.end(), d.end() - 1 - static_cast<long>(body.size()))) << k;
  }
  std::vector<uint8_t> again;
  for (const VisitedMessage& m : clouds) {
    EXPECT_EQ(m.ref.topic, 0u);
    EXPECT_EQ(m.ref.size, m.data.size());
    ASSERT_THAT(store->ReadMessage(m.ref, again), IsOk());
    EXPECT_EQ(again, m.data);
  }
}

TEST(McapStoreTest, VisitsSeveralTopicsInLogTimeOrder) {
  const auto store = OpenStoreOrDie(kRosDir + "points.mcap");
  ASSERT_NE(store, nullptr);
  const std::vector<VisitedMessage> all = VisitAll(*store, {3, 0});
  ASSERT_EQ(all.size(), 120u);
  for (size_t i = 1; i < all.size(); ++i) {
    ASSERT_LE(all[i - 1].ref.log_time_ns, all[i].ref.log_time_ns);
    if (all[i - 1].ref.log_time_ns == all[i].ref.log_time_ns) {
      EXPECT_EQ(all[i - 1].ref.topic, 0u) << "ties in file order: the scan was written first";
    }
  }
  EXPECT_THAT(store->ForEachMessage({4}, [](const MessageRef&, absl::Span<const uint8_t>) {
    return absl::OkStatus();
  }),
              StatusIs(absl::StatusCode::kInvalidArgument, "points.mcap: no topic 4"));
}

TEST(McapStoreTest, ReadsTheRos2BagsMcapFileUnderItsFormatName) {
  const auto store = OpenStoreOrDie(kRosDir + "ros2_mcap/ros2_mcap_0.mcap", "ROS 2 bag (MCAP)");
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->format(), "ROS 2 bag (MCAP)");
  ASSERT_EQ(store->topics().size(), 4u);
  const std::vector<VisitedMessage> odom = VisitAll(*store, {1});
  ASSERT_EQ(odom.size(), 60u);
  // nav_msgs/Odometry in CDR after the 4-byte encapsulation: stamp (8),
  // "map" (4 + 4), child_frame_id "livox_frame" (4 + 12), then
  // pose.pose.position.x at body offset 32 (8-aligned), byte 36 of the message.
  double x = 0;
  std::memcpy(&x, odom[0].data.data() + 36, 8);
  EXPECT_EQ(x, -0.001255100170520809);
}

TEST(McapStoreTest, NonRosChannelsAreListedButMarkedUndecodable) {
  const auto store = OpenStoreOrDie(kRosDir + "mcap_unit/interleaved.mcap");
  ASSERT_NE(store, nullptr);
  ASSERT_EQ(store->topics().size(), 2u);
  EXPECT_EQ(store->topics()[0].type, "json:A");
  EXPECT_TRUE(store->topics()[0].definition.empty());
  EXPECT_FALSE(IsRosEncodedTopic(store->topics()[0]));
  EXPECT_EQ(store->topics()[1].message_count, 4u);
}

TEST(McapStoreTest, TellsMcapFilesByTheirMagic) {
  EXPECT_TRUE(IsMcapFile(kRosDir + "points.mcap"));
  EXPECT_FALSE(IsMcapFile(kRosDir + "source_log/scans.csv"));
  EXPECT_FALSE(IsMcapFile(kRosDir + "no_such_file.mcap"));
  EXPECT_THAT(OpenMcapStore(kRosDir + "source_log/scans.csv"),
              StatusIs(absl::StatusCode::kInvalidArgument, "scans.csv: not an MCAP file"));
}

TEST(McapStoreTest, AFileCutShortGivesItsFirstMessagesThenTheDamage) {
  std::vector<uint8_t> bytes = McapStoreTestBytes(kRosDir + "points.mcap");
  bytes.resize(bytes.size() * 3 / 4);
  const std::string path = testing_util::MakeTempDir() + "/cut.mcap";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                              static_cast<std::streamsize>(bytes.size()));
  const auto store = OpenStoreOrDie(path);
  ASSERT_NE(store, nullptr);
  absl::Status status;
  const std::vector<VisitedMessage> clouds = VisitAll(*store, {0}, &status);
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kDataLoss, absl::StrCat(path, ": Chunk record at offset ")));
  EXPECT_GT(clouds.size(), 20u);
  EXPECT_LT(clouds.size(), 60u);
  const auto [t_ns, body] = SourceScanBody(5);
  EXPECT_TRUE(std::equal(body.begin(), body.end(), clouds[5].data.end() - 1 - static_cast<long>(body.size())));
}

TEST(McapStoreTest, ReadMessageIsSafeFromSeveralThreads) {
  const auto store = OpenStoreOrDie(kRosDir + "ros2_mcap/ros2_mcap_0.mcap");
  ASSERT_NE(store, nullptr);
  const std::vector<VisitedMessage> all = VisitAll(*store, {0, 1, 2, 3});
  std::vector<int> mismatches(2, 0);
  std::vector<std::thread> readers;
  for (int t = 0; t < 2; ++t) {
    readers.emplace_back([&, t] {
      std::vector<uint8_t> again;
      for (size_t i = 0; i < all.size(); ++i) {
        const VisitedMessage& m = all[t == 0 ? i : all.size() - 1 - i];
        if (!store->ReadMessage(m.ref, again).ok() || again != m.data) ++mismatches[static_cast<size_t>(t)];
      }
    });
  }
  for (std::thread& r : readers) r.join();
  EXPECT_THAT(mismatches, ElementsAre(0, 0));
}

}  // namespace
}  // namespace uavtrack::rosbag::mcap_store_test
