// OpenRos2Bag and the sqlite3 store against ROS 2 bags written by
// independent code (tests/fixtures/ros/write_db3.cjs: better-sqlite3 and
// Foxglove's CDR writer) from the fixture source log: the Humble layout
// (ros2_sqlite/) and Iron's, with message definitions (ros2_sqlite_iron.db3);
// and against bags made wrong here with sqlite3 itself.
#include "lib/rosbag/ros2_bag.h"

#include <sqlite3.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::rosbag {
namespace {

using ::testing::HasSubstr;

std::string Ros2Fixture(const std::string& name) {
  const char* dir = std::getenv("UAVTRACK_SOURCE_DIR");
  return absl::StrCat(dir != nullptr && *dir != '\0' ? dir : ".", "/tests/fixtures/ros/", name);
}

std::string ReadRos2TestFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string Ros2PcdBody(int scan) {
  char name[64];
  std::snprintf(name, sizeof name, "source_log/scans/%06d.pcd", scan);
  const std::string pcd = ReadRos2TestFile(Ros2Fixture(name));
  const size_t data = pcd.find("DATA binary\n");
  EXPECT_NE(data, std::string::npos);
  return pcd.substr(data + std::strlen("DATA binary\n"));
}

std::unique_ptr<MessageStore> OpenRos2OrDie(const std::string& path) {
  absl::StatusOr<std::unique_ptr<MessageStore>> store = OpenRos2Bag(path);
  EXPECT_TRUE(store.ok()) << store.status();
  return store.ok() ? std::move(store).value() : nullptr;
}

size_t Ros2TopicIndex(const MessageStore& store, const std::string& name) {
  for (size_t i = 0; i < store.topics().size(); ++i) {
    if (store.topics()[i].name == name) return i;
  }
  ADD_FAILURE() << "no topic " << name;
  return 0;
}

struct Ros2Message {
  MessageRef ref;
  std::vector<uint8_t> bytes;
};

std::vector<Ros2Message> AllRos2Messages(const MessageStore& store, std::vector<size_t> topics) {
  std::vector<Ros2Message> out;
  const absl::Status s = store.ForEachMessage(topics, [&](const MessageRef& ref, absl::Span<const uint8_t> bytes) {
    out.push_back({ref, std::vector<uint8_t>(bytes.begin(), bytes.end())});
    return absl::OkStatus();
  });
  EXPECT_TRUE(s.ok()) << s;
  return out;
}

// Reads CDR (little-endian, XCDR1) after the 4-byte encapsulation header;
// alignment counts from the end of that header.
class Ros2CdrWalk {
 public:
  explicit Ros2CdrWalk(const std::vector<uint8_t>& b) : b_(b) {}
  uint32_t U32() {
    at_ = (at_ + 3) / 4 * 4;
    uint32_t v;
    std::memcpy(&v, b_.data() + 4 + at_, 4);
    at_ += 4;
    return v;
  }
  uint8_t U8() { return b_[4 + at_++]; }
  std::string Bytes(uint32_t n) {
    std::string s(reinterpret_cast<const char*>(b_.data()) + 4 + at_, n);
    at_ += n;
    return s;
  }
  std::string String() { return Bytes(U32()); }  // with its NUL

 private:
  const std::vector<uint8_t>& b_;
  size_t at_ = 0;
};

// sensor_msgs/msg/PointCloud2's data and stamp.
std::string Ros2PointCloudData(const std::vector<uint8_t>& b, int64_t* stamp_ns) {
  Ros2CdrWalk w(b);
  const uint32_t sec = w.U32();
  *stamp_ns = int64_t{sec} * 1'000'000'000 + w.U32();
  w.String();  // frame_id
  w.U32();     // height
  w.U32();     // width
  for (uint32_t f = w.U32(); f > 0; --f) {
    w.String();
    w.U32();
    w.U8();
    w.U32();
  }
  w.U8();   // is_bigendian
  w.U32();  // point_step
  w.U32();  // row_step
  return w.Bytes(w.U32());
}

TEST(Ros2BagTest, RecognizesFoldersMetadataAndDb3) {
  EXPECT_TRUE(IsRos2BagDir(Ros2Fixture("ros2_sqlite")));
  EXPECT_TRUE(IsRos2BagDir(Ros2Fixture("ros2_sqlite/metadata.yaml")));
  EXPECT_TRUE(IsRos2BagDir(Ros2Fixture("ros2_sqlite_iron.db3")));
  EXPECT_FALSE(IsRos2BagDir(Ros2Fixture("source_log")));
  EXPECT_FALSE(IsRos2BagDir(Ros2Fixture("source_log/scans.csv")));
  EXPECT_FALSE(IsRos2BagDir("/nonexistent"));
}

TEST(Ros2BagTest, HumbleFolderTopicsCountsAndTimes) {
  const std::unique_ptr<MessageStore> store = OpenRos2OrDie(Ros2Fixture("ros2_sqlite"));
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->format(), "ROS 2 bag (sqlite3)");
  EXPECT_EQ(store->path(), Ros2Fixture("ros2_sqlite"));
  ASSERT_EQ(store->topics().size(), 4u);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"/livox/lidar", "sensor_msgs/msg/PointCloud2"},
      {"/odom", "nav_msgs/msg/Odometry"},
      {"/uav1/pose", "geometry_msgs/msg/PoseStamped"},
      {"/uav2/pose", "geometry_msgs/msg/PoseStamped"}};
  for (size_t i = 0; i < expected.size(); ++i) {
    const Topic& t = store->topics()[i];
    EXPECT_EQ(t.name, expected[i].first);
    EXPECT_EQ(t.type, expected[i].second);
    EXPECT_EQ(t.encoding, MessageEncoding::kCdr);
    EXPECT_EQ(t.definition, "");  // Humble stores none
    EXPECT_EQ(t.message_count, 60u);
    EXPECT_EQ(t.first_ns, 1700000000000000000);
    EXPECT_EQ(t.last_ns, 1700000005900000000);
  }
}

TEST(Ros2BagTest, MetadataPathOpensTheFolder) {
  const std::unique_ptr<MessageStore> store = OpenRos2OrDie(Ros2Fixture("ros2_sqlite/metadata.yaml"));
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->topics().size(), 4u);
  EXPECT_EQ(AllRos2Messages(*store, {0, 1, 2, 3}).size(), 240u);
}

TEST(Ros2BagTest, PointCloudDataIsThePcdBodyAndStampsAreTheScans) {
  const std::unique_ptr<MessageStore> store = OpenRos2OrDie(Ros2Fixture("ros2_sqlite"));
  ASSERT_NE(store, nullptr);
  const std::vector<Ros2Message> scans = AllRos2Messages(*store, {Ros2TopicIndex(*store, "/livox/lidar")});
  ASSERT_EQ(scans.size(), 60u);
  for (int k = 0; k < 60; ++k) {
    ASSERT_GE(scans[k].bytes.size(), 4u);
    EXPECT_EQ(scans[k].bytes[1], 1) << "CDR little-endian encapsulation";
    int64_t stamp = 0;
    EXPECT_EQ(Ros2PointCloudData(scans[k].bytes, &stamp), Ros2PcdBody(k)) << "scan " << k;
    EXPECT_EQ(stamp, 1700000000000000000 + int64_t{k} * 100'000'000);
    EXPECT_EQ(scans[k].ref.log_time_ns, stamp);
  }
}

TEST(Ros2BagTest, LogTimeOrderAcrossTopicsAndReadMessageAgrees) {
  const std::unique_ptr<MessageStore> store = OpenRos2OrDie(Ros2Fixture("ros2_sqlite"));
  ASSERT_NE(store, nullptr);
  const std::vector<Ros2Message> all = AllRos2Messages(*store, {0, 1, 2, 3});
  ASSERT_EQ(all.size(), 240u);
  std::vector<uint8_t> out;
  for (size_t i = 0; i < all.size(); ++i) {
    if (i > 0) {
      ASSERT_LE(all[i - 1].ref.log_time_ns, all[i].ref.log_time_ns);
      if (all[i - 1].ref.log_time_ns == all[i].ref.log_time_ns) {
        EXPECT_LT(all[i - 1].ref.offset, all[i].ref.offset);
      }
    }
    ASSERT_TRUE(store->ReadMessage(all[i].ref, out).ok());
    EXPECT_EQ(out, all[i].bytes) << i;
    EXPECT_EQ(out.size(), all[i].ref.size);
  }
  MessageRef wrong = all[0].ref;
  wrong.topic = (wrong.topic + 1) % 4;
  const absl::Status s = store->ReadMessage(wrong, out);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr(absl::StrCat("row ", wrong.offset)));
}

TEST(Ros2BagTest, IronDb3HasDefinitions) {
  const std::unique_ptr<MessageStore> store = OpenRos2OrDie(Ros2Fixture("ros2_sqlite_iron.db3"));
  ASSERT_NE(store, nullptr);
  ASSERT_EQ(store->topics().size(), 4u);
  for (const Topic& t : store->topics()) EXPECT_EQ(t.message_count, 10u) << t.name;
  const Topic& cloud = store->topics()[Ros2TopicIndex(*store, "/livox/lidar")];
  EXPECT_THAT(cloud.definition, HasSubstr("sensor_msgs/PointField[] fields"));
  EXPECT_THAT(cloud.definition, HasSubstr("\nMSG: std_msgs/Header\n"));
  EXPECT_THAT(store->topics()[Ros2TopicIndex(*store, "/uav2/pose")].definition,
              HasSubstr("MSG: geometry_msgs/Quaternion"));
  const std::vector<Ros2Message> scans = AllRos2Messages(*store, {Ros2TopicIndex(*store, "/livox/lidar")});
  ASSERT_EQ(scans.size(), 10u);
  int64_t stamp;
  EXPECT_EQ(Ros2PointCloudData(scans[9].bytes, &stamp), Ros2PcdBody(9));
}

// An MCAP-storage bag folder goes to the MCAP store (mcap_store.h), named
// as a ROS 2 bag; its scans are the same PCD bodies.
TEST(Ros2BagTest, McapStorageFolder) {
  const std::unique_ptr<MessageStore> store = OpenRos2OrDie(Ros2Fixture("ros2_mcap"));
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->format(), "ROS 2 bag (MCAP)");
  ASSERT_EQ(store->topics().size(), 4u);
  const std::vector<Ros2Message> scans = AllRos2Messages(*store, {Ros2TopicIndex(*store, "/livox/lidar")});
  ASSERT_EQ(scans.size(), 60u);
  int64_t stamp;
  EXPECT_EQ(Ros2PointCloudData(scans[59].bytes, &stamp), Ros2PcdBody(59));
  EXPECT_EQ(stamp, 1700000005900000000);
}

// A copy of the Humble db3 with `sql` run on it, in a bag folder of its own.
std::string EditedRos2Bag(const std::string& sql) {
  const std::string dir = testing_util::MakeTempDir();
  std::filesystem::copy_file(Ros2Fixture("ros2_sqlite/ros2_sqlite_0.db3"), dir + "/ros2_sqlite_0.db3");
  std::filesystem::copy_file(Ros2Fixture("ros2_sqlite/metadata.yaml"), dir + "/metadata.yaml");
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open((dir + "/ros2_sqlite_0.db3").c_str(), &db), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
  return dir;
}

TEST(Ros2BagTest, NonCdrTopicIsRefusedByName) {
  const std::string dir = EditedRos2Bag("UPDATE topics SET serialization_format = 'json' WHERE name = '/odom'");
  const absl::StatusOr<std::unique_ptr<MessageStore>> store = OpenRos2Bag(dir);
  EXPECT_EQ(store.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(store.status().message(), HasSubstr(dir + "/ros2_sqlite_0.db3"));
  EXPECT_THAT(store.status().message(), HasSubstr("topic /odom"));
  EXPECT_THAT(store.status().message(), HasSubstr("'json'"));
}

TEST(Ros2BagTest, MissingMetadataAndMissingStorageFile) {
  const std::string empty = testing_util::MakeTempDir();
  const absl::StatusOr<std::unique_ptr<MessageStore>> none = OpenRos2Bag(empty);
  EXPECT_EQ(none.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(none.status().message(), HasSubstr(empty + "/metadata.yaml"));

  const std::string dir = testing_util::MakeTempDir();
  std::filesystem::copy_file(Ros2Fixture("ros2_sqlite/metadata.yaml"), dir + "/metadata.yaml");
  const absl::StatusOr<std::unique_ptr<MessageStore>> missing = OpenRos2Bag(dir);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.status().message(), HasSubstr("ros2_sqlite_0.db3"));
  EXPECT_THAT(missing.status().message(), HasSubstr(dir));
}

std::string Ros2Metadata(const std::string& storage, const std::vector<std::string>& files,
                         const std::string& compression = "") {
  std::string text = absl::StrCat("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: ", storage,
                                  "\n  compression_format: \"", compression, "\"\n  relative_file_paths:\n");
  for (const std::string& f : files) absl::StrAppend(&text, "    - ", f, "\n");
  return text;
}

TEST(Ros2BagTest, UnknownStorageCompressionAndBadMetadata) {
  const std::string dir = testing_util::MakeTempDir();
  std::filesystem::copy_file(Ros2Fixture("ros2_sqlite/ros2_sqlite_0.db3"), dir + "/a.db3");
  const auto open_with = [&](const std::string& metadata) {
    std::ofstream(dir + "/metadata.yaml") << metadata;
    return OpenRos2Bag(dir).status();
  };
  EXPECT_THAT(open_with(Ros2Metadata("rosbag_v2", {"a.db3"})).message(), HasSubstr("storage 'rosbag_v2'"));
  EXPECT_THAT(open_with(Ros2Metadata("sqlite3", {"a.db3"}, "zstd")).message(), HasSubstr("compressed bag (zstd)"));
  EXPECT_THAT(open_with(Ros2Metadata("mcap", {"a.mcap", "b.mcap"})).message(), HasSubstr("lists storage file a.mcap"));
  std::ofstream(dir + "/a.mcap") << "x";
  std::ofstream(dir + "/b.mcap") << "x";
  EXPECT_THAT(open_with(Ros2Metadata("mcap", {"a.mcap", "b.mcap"})).message(), HasSubstr("split MCAP bag of 2 files"));
  EXPECT_THAT(open_with("topics: []\n").message(), HasSubstr("not rosbag2 metadata"));
  EXPECT_THAT(open_with("rosbag2_bagfile_information:\n  version: 5\n").message(),
              HasSubstr("without storage_identifier"));
  EXPECT_TRUE(open_with(Ros2Metadata("sqlite3", {"a.db3"})).ok());
  EXPECT_TRUE(open_with("rosbag2_bagfile_information:\n  storage_identifier: 'sqlite3'\n"
                        "  relative_file_paths: [a.db3]\n").ok());
}

TEST(Ros2BagTest, SplitBagIsReadInOrder) {
  const std::string first = EditedRos2Bag("DELETE FROM messages WHERE timestamp >= 1700000003000000000");
  const std::string second = EditedRos2Bag("DELETE FROM messages WHERE timestamp < 1700000003000000000");
  std::filesystem::rename(second + "/ros2_sqlite_0.db3", first + "/ros2_sqlite_1.db3");
  std::ofstream(first + "/metadata.yaml") << Ros2Metadata("sqlite3", {"ros2_sqlite_0.db3", "ros2_sqlite_1.db3"});
  const std::unique_ptr<MessageStore> split = OpenRos2OrDie(first);
  const std::unique_ptr<MessageStore> whole = OpenRos2OrDie(Ros2Fixture("ros2_sqlite"));
  ASSERT_NE(split, nullptr);
  ASSERT_NE(whole, nullptr);
  ASSERT_EQ(split->topics().size(), 4u);
  for (size_t t = 0; t < 4; ++t) {
    EXPECT_EQ(split->topics()[t].message_count, 60u);
    EXPECT_EQ(split->topics()[t].last_ns, whole->topics()[t].last_ns);
  }
  const std::vector<Ros2Message> a = AllRos2Messages(*split, {0, 1, 2, 3});
  const std::vector<Ros2Message> b = AllRos2Messages(*whole, {0, 1, 2, 3});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].bytes, b[i].bytes) << i;
  std::vector<uint8_t> out;
  ASSERT_TRUE(split->ReadMessage(a.back().ref, out).ok());
  EXPECT_EQ(a.back().ref.inner, 1u);
  EXPECT_EQ(out, a.back().bytes);

  std::ofstream(first + "/metadata.yaml") << Ros2Metadata("sqlite3", {"ros2_sqlite_1.db3", "ros2_sqlite_0.db3"});
  const absl::StatusOr<std::unique_ptr<MessageStore>> overlapping = OpenRos2Bag(first);
  EXPECT_EQ(overlapping.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(overlapping.status().message(), HasSubstr("split bag of 2 files"));
}

TEST(Ros2BagTest, GarbageAndCorruptDb3) {
  const std::string garbage = testing_util::WriteTempFile("x.db3", std::string(8192, 'g'));
  const absl::StatusOr<std::unique_ptr<MessageStore>> g = OpenRos2Bag(garbage);
  EXPECT_EQ(g.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(g.status().message(), HasSubstr(garbage));

  // sqlite3's magic, then garbage: sqlite3 says it is no database.
  const std::string fake =
      testing_util::WriteTempFile("fake.db3", std::string("SQLite format 3\0", 16) + std::string(8192, 'g'));
  const absl::StatusOr<std::unique_ptr<MessageStore>> f = OpenRos2Bag(fake);
  EXPECT_FALSE(f.ok());
  EXPECT_THAT(f.status().message(), HasSubstr(fake));

  // The fixture with its pages after the first 64 KiB overwritten: sqlite3
  // finds the damage when opening or while reading messages.
  std::string db = ReadRos2TestFile(Ros2Fixture("ros2_sqlite/ros2_sqlite_0.db3"));
  for (size_t i = 65536; i < db.size(); i += 4096) db.replace(i, 64, std::string(64, '\xa5'));
  const std::string corrupt = testing_util::WriteTempFile("corrupt.db3", db);
  const absl::StatusOr<std::unique_ptr<MessageStore>> c = OpenRos2Bag(corrupt);
  absl::Status status = c.status();
  if (c.ok()) {
    status = (*c)->ForEachMessage({0, 1, 2, 3}, [](const MessageRef&, absl::Span<const uint8_t>) {
      return absl::OkStatus();
    });
  }
  EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss) << status;
  EXPECT_THAT(status.message(), HasSubstr(corrupt));
}

}  // namespace
}  // namespace uavtrack::rosbag
