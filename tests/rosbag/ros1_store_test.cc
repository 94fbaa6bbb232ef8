// OpenRos1Store against bags written by Debian's python3-rosbag, the
// reference writer (tests/fixtures/ros/write_ros1_bag.py, run here from the
// fixture source log), uncompressed, bz2 and lz4; and against bags cut short
// or overwritten with garbage.
#include "lib/rosbag/ros1_store.h"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::rosbag {
namespace {

using ::testing::HasSubstr;

std::string Ros1TestSourceDir() {
  const char* dir = std::getenv("UAVTRACK_SOURCE_DIR");
  return dir != nullptr && *dir != '\0' ? dir : ".";
}

std::string ReadRos1TestFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Writes the fixture bag with these options of write_ros1_bag.py (once per
// options and test process); returns its path.
const std::string& WrittenRos1Bag(const std::string& options) {
  static auto* bags = new std::map<std::string, std::string>;
  auto it = bags->find(options);
  if (it != bags->end()) return it->second;
  const std::string path = testing_util::MakeTempDir() + "/fixture.bag";
  const testing_util::CommandResult r = testing_util::RunCommand(absl::StrCat(
      "/usr/bin/python3 ", Ros1TestSourceDir(), "/tests/fixtures/ros/write_ros1_bag.py ", path, " ", options));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return (*bags)[options] = path;
}

// The body of a binary PCD: the bytes after the "DATA binary" line.
std::string PcdBody(int scan) {
  const std::string pcd = ReadRos1TestFile(
      absl::StrCat(Ros1TestSourceDir(), "/tests/fixtures/ros/source_log/scans/", scan / 100000 % 10,
                   scan / 10000 % 10, scan / 1000 % 10, scan / 100 % 10, scan / 10 % 10, scan % 10, ".pcd"));
  const size_t data = pcd.find("DATA binary\n");
  EXPECT_NE(data, std::string::npos);
  return pcd.substr(data + std::strlen("DATA binary\n"));
}

std::unique_ptr<MessageStore> OpenRos1OrDie(const std::string& path) {
  absl::StatusOr<std::unique_ptr<MessageStore>> store = OpenRos1Store(path);
  EXPECT_TRUE(store.ok()) << store.status();
  return store.ok() ? std::move(store).value() : nullptr;
}

size_t Ros1TopicIndex(const MessageStore& store, const std::string& name) {
  for (size_t i = 0; i < store.topics().size(); ++i) {
    if (store.topics()[i].name == name) return i;
  }
  ADD_FAILURE() << "no topic " << name;
  return 0;
}

struct Ros1Message {
  MessageRef ref;
  std::vector<uint8_t> bytes;
};

std::vector<Ros1Message> AllRos1Messages(const MessageStore& store, std::vector<size_t> topics) {
  std::vector<Ros1Message> out;
  const absl::Status s = store.ForEachMessage(topics, [&](const MessageRef& ref, absl::Span<const uint8_t> bytes) {
    out.push_back({ref, std::vector<uint8_t>(bytes.begin(), bytes.end())});
    return absl::OkStatus();
  });
  EXPECT_TRUE(s.ok()) << s;
  return out;
}

uint32_t Ros1U32At(const std::vector<uint8_t>& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// A PointCloud2's serialized data array, located by walking its fields
// (Header: seq, stamp, frame_id; height, width, fields[], is_bigendian,
// point_step, row_step, data[], is_dense).
std::string PointCloudData(const std::vector<uint8_t>& b, int64_t* stamp_ns) {
  *stamp_ns = int64_t{Ros1U32At(b, 4)} * 1'000'000'000 + Ros1U32At(b, 8);
  size_t at = 12 + 4 + Ros1U32At(b, 12) + 8;  // frame_id, height, width
  const uint32_t fields = Ros1U32At(b, at);
  at += 4;
  for (uint32_t f = 0; f < fields; ++f) at += 4 + Ros1U32At(b, at) + 4 + 1 + 4;  // name, offset, datatype, count
  at += 1 + 4 + 4;  // is_bigendian, point_step, row_step
  const uint32_t size = Ros1U32At(b, at);
  return std::string(reinterpret_cast<const char*>(b.data()) + at + 4, size);
}

TEST(Ros1StoreTest, RecognizesTheVersionLine) {
  EXPECT_TRUE(IsRos1Bag(WrittenRos1Bag("")));
  EXPECT_FALSE(IsRos1Bag(testing_util::WriteTempFile("x.bag", "#ROSBAG V1.2\n")));
  EXPECT_FALSE(IsRos1Bag("/nonexistent/x.bag"));
}

TEST(Ros1StoreTest, TopicsTypesCountsAndTimes) {
  const std::unique_ptr<MessageStore> store = OpenRos1OrDie(WrittenRos1Bag(""));
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->format(), "ROS 1 bag");
  const std::map<std::string, std::string> types = {{"/livox/lidar", "sensor_msgs/PointCloud2"},
                                                    {"/odom", "nav_msgs/Odometry"},
                                                    {"/uav1/pose", "geometry_msgs/PoseStamped"},
                                                    {"/uav2/pose", "geometry_msgs/PoseStamped"}};
  ASSERT_EQ(store->topics().size(), 4u);
  for (const Topic& t : store->topics()) {
    ASSERT_EQ(types.count(t.name), 1u) << t.name;
    EXPECT_EQ(t.type, types.at(t.name));
    EXPECT_EQ(t.encoding, MessageEncoding::kRos1);
    EXPECT_EQ(t.message_count, 60u) << t.name;
    EXPECT_EQ(t.first_ns, 1700000000000000000) << t.name;
    EXPECT_EQ(t.last_ns, 1700000005900000000) << t.name;
  }
  const Topic& cloud = store->topics()[Ros1TopicIndex(*store, "/livox/lidar")];
  EXPECT_THAT(cloud.definition, HasSubstr("PointField[] fields"));
  EXPECT_THAT(cloud.definition, HasSubstr("MSG: std_msgs/Header"));
  EXPECT_THAT(store->topics()[Ros1TopicIndex(*store, "/odom")].definition,
              HasSubstr("geometry_msgs/PoseWithCovariance pose"));
}

TEST(Ros1StoreTest, PointCloudDataIsThePcdBodyAndStampsAreTheScans) {
  const std::unique_ptr<MessageStore> store = OpenRos1OrDie(WrittenRos1Bag(""));
  ASSERT_NE(store, nullptr);
  const std::vector<Ros1Message> scans = AllRos1Messages(*store, {Ros1TopicIndex(*store, "/livox/lidar")});
  ASSERT_EQ(scans.size(), 60u);
  for (int k = 0; k < 60; ++k) {
    int64_t stamp = 0;
    EXPECT_EQ(PointCloudData(scans[k].bytes, &stamp), PcdBody(k)) << "scan " << k;
    EXPECT_EQ(stamp, 1700000000000000000 + int64_t{k} * 100'000'000) << "scan " << k;
    EXPECT_EQ(scans[k].ref.log_time_ns, stamp);
  }
}

TEST(Ros1StoreTest, OdomStampsAreTheTumTextsExactly) {
  const std::unique_ptr<MessageStore> store = OpenRos1OrDie(WrittenRos1Bag(""));
  ASSERT_NE(store, nullptr);
  const std::vector<Ros1Message> odom = AllRos1Messages(*store, {Ros1TopicIndex(*store, "/odom")});
  ASSERT_EQ(odom.size(), 60u);
  // ego_poses.txt line 2 (the second pose): "1700000000.100000000 0.0539313809900358 ..."
  EXPECT_EQ(Ros1U32At(odom[1].bytes, 4), 1700000000u);
  EXPECT_EQ(Ros1U32At(odom[1].bytes, 8), 100000000u);
  double x;
  const size_t frame = 12 + 4 + Ros1U32At(odom[1].bytes, 12);
  const size_t child = frame + 4 + Ros1U32At(odom[1].bytes, frame);
  std::memcpy(&x, odom[1].bytes.data() + child, 8);
  EXPECT_EQ(x, 0.05393138099003588);
}

TEST(Ros1StoreTest, AllTopicsInLogTimeOrderTiesInFileOrder) {
  const std::unique_ptr<MessageStore> store = OpenRos1OrDie(WrittenRos1Bag(""));
  ASSERT_NE(store, nullptr);
  const std::vector<Ros1Message> all = AllRos1Messages(*store, {0, 1, 2, 3});
  ASSERT_EQ(all.size(), 240u);
  for (size_t i = 1; i < all.size(); ++i) {
    const MessageRef& a = all[i - 1].ref;
    const MessageRef& b = all[i].ref;
    ASSERT_LE(a.log_time_ns, b.log_time_ns) << i;
    if (a.log_time_ns == b.log_time_ns) {
      EXPECT_TRUE(a.offset < b.offset || (a.offset == b.offset && uint32_t(a.inner) < uint32_t(b.inner))) << i;
    }
  }
}

TEST(Ros1StoreTest, ReadMessageGivesTheSameBytesAsForEach) {
  const std::unique_ptr<MessageStore> store = OpenRos1OrDie(WrittenRos1Bag("--compression lz4"));
  ASSERT_NE(store, nullptr);
  const std::vector<Ros1Message> all = AllRos1Messages(*store, {0, 1, 2, 3});
  std::vector<uint8_t> out;
  for (size_t i = all.size(); i-- > 0;) {  // backwards: every read a different chunk from the last
    ASSERT_TRUE(store->ReadMessage(all[i].ref, out).ok()) << i;
    EXPECT_EQ(out, all[i].bytes) << i;
    EXPECT_EQ(out.size(), all[i].ref.size);
  }
}

// librosbag keeps one file position and one decompressed chunk per Bag;
// reads from several threads at once must still give each message's bytes.
TEST(Ros1StoreTest, ReadMessageFromSeveralThreads) {
  const std::unique_ptr<MessageStore> store = OpenRos1OrDie(WrittenRos1Bag("--compression lz4"));
  ASSERT_NE(store, nullptr);
  const std::vector<Ros1Message> all = AllRos1Messages(*store, {0, 1, 2, 3});
  std::vector<int> wrong(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      std::vector<uint8_t> out;
      for (size_t i = t; i < all.size() * 3; i += 4) {  // each thread in its own order through the chunks
        const Ros1Message& m = all[(i * 7) % all.size()];
        if (!store->ReadMessage(m.ref, out).ok() || out != m.bytes) ++wrong[t];
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(wrong, std::vector<int>(4, 0));
}

TEST(Ros1StoreTest, CompressedBagsGiveIdenticalMessages) {
  const std::unique_ptr<MessageStore> plain = OpenRos1OrDie(WrittenRos1Bag(""));
  ASSERT_NE(plain, nullptr);
  const std::vector<Ros1Message> expected = AllRos1Messages(*plain, {0, 1, 2, 3});
  for (const char* compression : {"bz2", "lz4"}) {
    const std::unique_ptr<MessageStore> store = OpenRos1OrDie(WrittenRos1Bag(absl::StrCat("--compression ", compression)));
    ASSERT_NE(store, nullptr);
    const std::vector<Ros1Message> got = AllRos1Messages(*store, {0, 1, 2, 3});
    ASSERT_EQ(got.size(), expected.size()) << compression;
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(store->topics()[got[i].ref.topic].name, plain->topics()[expected[i].ref.topic].name);
      EXPECT_EQ(got[i].ref.log_time_ns, expected[i].ref.log_time_ns);
      EXPECT_EQ(got[i].bytes, expected[i].bytes) << compression << " message " << i;
    }
  }
}

TEST(Ros1StoreTest, TwoConnectionsOnOneTopicAreOneTopic) {
  const std::string& path = WrittenRos1Bag("--split_odom");
  const std::unique_ptr<MessageStore> store = OpenRos1OrDie(path);
  ASSERT_NE(store, nullptr);
  ASSERT_EQ(store->topics().size(), 4u);
  const size_t odom = Ros1TopicIndex(*store, "/odom");
  EXPECT_EQ(store->topics()[odom].message_count, 60u);
  const std::vector<Ros1Message> messages = AllRos1Messages(*store, {odom});
  ASSERT_EQ(messages.size(), 60u);
  EXPECT_NE(messages.front().ref.inner >> 32, messages.back().ref.inner >> 32);  // two connections
  std::vector<uint8_t> out;
  ASSERT_TRUE(store->ReadMessage(messages.back().ref, out).ok());
  EXPECT_EQ(out, messages.back().bytes);
}

TEST(Ros1StoreTest, LivoxCustomMsgTopic) {
  const std::unique_ptr<MessageStore> store = OpenRos1OrDie(WrittenRos1Bag("--custom_msg"));
  ASSERT_NE(store, nullptr);
  const Topic& lidar = store->topics()[Ros1TopicIndex(*store, "/livox/lidar")];
  EXPECT_EQ(lidar.type, "livox_ros_driver/CustomMsg");
  EXPECT_THAT(lidar.definition, HasSubstr("MSG: livox_ros_driver/CustomPoint"));
  const std::vector<Ros1Message> scans = AllRos1Messages(*store, {Ros1TopicIndex(*store, "/livox/lidar")});
  ASSERT_EQ(scans.size(), 60u);
  // header (seq, stamp, frame_id), timebase, point_num, lidar_id, rsvd[3], points[]: 19 bytes a point.
  const std::vector<uint8_t>& b = scans[3].bytes;
  const size_t after_header = 12 + 4 + Ros1U32At(b, 12);
  const uint32_t points = Ros1U32At(b, after_header + 8);
  EXPECT_EQ(PcdBody(3).size(), points * 20u);
  EXPECT_EQ(Ros1U32At(b, after_header + 8 + 4 + 1 + 3), points);
  EXPECT_EQ(b.size(), after_header + 8 + 4 + 1 + 3 + 4 + points * 19u);
}

TEST(Ros1StoreTest, ABadRefIsRefused) {
  const std::unique_ptr<MessageStore> store = OpenRos1OrDie(WrittenRos1Bag(""));
  ASSERT_NE(store, nullptr);
  MessageRef ref = AllRos1Messages(*store, {0}).front().ref;
  ref.inner += 1;
  std::vector<uint8_t> out;
  const absl::Status s = store->ReadMessage(ref, out);
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr(store->path()));
  EXPECT_FALSE(store->ForEachMessage({7}, [](const MessageRef&, absl::Span<const uint8_t>) {
                      return absl::OkStatus();
                    }).ok());
}

TEST(Ros1StoreTest, MissingAndGarbageFiles) {
  const absl::StatusOr<std::unique_ptr<MessageStore>> missing = OpenRos1Store("/nonexistent/x.bag");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  const std::string garbage = testing_util::WriteTempFile("garbage.bag", std::string(5000, '\x7f'));
  const absl::StatusOr<std::unique_ptr<MessageStore>> g = OpenRos1Store(garbage);
  EXPECT_EQ(g.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(g.status().message(), HasSubstr(garbage));
  // The version line, then garbage: lengths that run past the end.
  const std::string header_then_garbage =
      testing_util::WriteTempFile("g2.bag", "#ROSBAG V2.0\n" + std::string(5000, '\x7f'));
  const absl::StatusOr<std::unique_ptr<MessageStore>> g2 = OpenRos1Store(header_then_garbage);
  EXPECT_EQ(g2.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(g2.status().message(), HasSubstr("offset 13"));
}

// A bag cut at many lengths (inside the file header, a chunk, the index):
// an error naming the file, or (cut exactly at a record's end after the
// index, impossible here) a store; never a crash.
TEST(Ros1StoreTest, TruncatedBagsAreRefused) {
  for (const char* options : {"", "--compression lz4", "--compression bz2"}) {
    const std::string bag = ReadRos1TestFile(WrittenRos1Bag(options));
    const std::string dir = testing_util::MakeTempDir();
    for (size_t length : {size_t{13}, size_t{20}, size_t{4100}, size_t{4200}, bag.size() / 3, bag.size() / 2,
                          bag.size() - 5000, bag.size() - 100, bag.size() - 1}) {
      const std::string path = absl::StrCat(dir, "/cut_", length, ".bag");
      std::ofstream(path, std::ios::binary) << bag.substr(0, length);
      const absl::StatusOr<std::unique_ptr<MessageStore>> store = OpenRos1Store(path);
      ASSERT_FALSE(store.ok()) << options << " cut at " << length;
      EXPECT_THAT(store.status().message(), HasSubstr(path));
      EXPECT_EQ(store.status().code(), absl::StatusCode::kDataLoss) << store.status();
    }
  }
}

// Opens the bag at `path` (it must open) and reads every message of its
// four topics: the first error.
absl::Status ReadEveryMessage(const std::string& path) {
  const std::unique_ptr<MessageStore> store = OpenRos1OrDie(path);
  if (store == nullptr) return absl::InternalError("the bag does not open");
  return store->ForEachMessage({0, 1, 2, 3}, [](const MessageRef&, absl::Span<const uint8_t>) {
    return absl::OkStatus();
  });
}

// A bz2 chunk whose stream is damaged (bytes overwritten inside it) is
// refused when its messages are read, naming the file and the chunk; the
// fuzzer's input fuzz/regressions/ros1_bag/bz2_chunk_message_header_overrun
// decompresses into a message header that runs past the chunk.
TEST(Ros1StoreTest, DamagedBz2ChunkIsRefusedWhenRead) {
  std::string bag = ReadRos1TestFile(WrittenRos1Bag("--compression bz2"));
  const size_t stream = bag.find("BZh9");
  ASSERT_NE(stream, std::string::npos);
  for (size_t i = stream + 40; i < stream + 60; ++i) bag[i] = static_cast<char>(bag[i] ^ 0x5a);
  const std::string path = testing_util::WriteTempFile("damaged_bz2.bag", bag);
  const absl::Status s = ReadEveryMessage(path);
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(s.message(), HasSubstr(path));
  EXPECT_THAT(s.message(), HasSubstr("bz2 chunk"));
}

// A byte overwritten inside an uncompressed chunk's message record header
// is caught when the message is read, naming the topic and its offset.
TEST(Ros1StoreTest, CorruptMessageRecordNamesTopicAndOffset) {
  std::string bag = ReadRos1TestFile(WrittenRos1Bag(""));
  const size_t op = bag.find(std::string("op=\x02", 4), 4200);
  ASSERT_NE(op, std::string::npos);
  bag[op + 3] = '\x09';
  const std::string path = testing_util::WriteTempFile("corrupt.bag", bag);
  const absl::Status s = ReadEveryMessage(path);
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(s.message(), HasSubstr(path));
  EXPECT_THAT(s.message(), HasSubstr("topic /"));
  EXPECT_THAT(s.message(), HasSubstr("chunk offset"));
}

}  // namespace
}  // namespace uavtrack::rosbag
