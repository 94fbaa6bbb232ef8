// Reading one scan again from a ROS recording (lib/rosbag's ReadMessage,
// what a tool does when it reaches a scan): a 20,000-point
// sensor_msgs/PointCloud2 (400 kB, a Mid-360 frame) from a ROS 1 bag,
// uncompressed and lz4, both written by Debian's python3-rosbag
// (tests/fixtures/ros/write_ros1_bag.py), and from a ROS 2 sqlite3 bag
// written here with rosbag2's tables. Ten scans, read in turn; librosbag
// keeps the last chunk it decompressed, so a compressed bag's figure
// depends on how many reads need a new chunk. The files are read from the
// page cache.
// Figures: bench/README.md.
#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <stdlib.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "lib/io/pcd_file.h"
#include "lib/rosbag/ros1_store.h"
#include "lib/rosbag/ros2_bag.h"

namespace uavtrack::rosbag {
namespace {

constexpr int kPoints = 20'000;
constexpr int kScans = 10;
constexpr int64_t kFirstNs = 1'700'000'000'000'000'000;

std::string BenchTempDir() {
  std::string pattern = std::filesystem::temp_directory_path().string() + "/uavtrack_rosbag_bench_XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) std::abort();
  return pattern;
}

// A source log in the layout write_ros1_bag.py reads: kScans binary PCDs of
// Mid-360-like points, their times, one pose each, no ground truth.
void WriteSourceLog(const std::string& dir) {
  std::filesystem::create_directories(dir + "/scans");
  std::mt19937 rng(20'000);
  std::uniform_real_distribution<float> coordinate(-40.0f, 40.0f), intensity(0.0f, 255.0f);
  std::uniform_int_distribution<uint32_t> offset(0, 99'999'999);
  std::ofstream scans(dir + "/scans.csv"), poses(dir + "/ego_poses.txt");
  std::ofstream(dir + "/ground_truth.csv") << "t_ns,target_id,x,y,z,visible\n";
  scans << "index,t_ns,file\n";
  for (int k = 0; k < kScans; ++k) {
    Scan scan;
    scan.t_ns = kFirstNs + int64_t{k} * 100'000'000;
    for (int i = 0; i < kPoints; ++i) {
      scan.points.push_back({coordinate(rng), coordinate(rng), coordinate(rng), intensity(rng)});
      scan.time_offset_ns.push_back(offset(rng));
    }
    char name[32];
    std::snprintf(name, sizeof name, "scans/%06d.pcd", k);
    if (!io::WritePcdFile(dir + "/" + name, scan).ok()) std::abort();
    scans << k << "," << scan.t_ns << "," << name << "\n";
    poses << "1700000000." << k << "00000000 0 0 0 0 0 0 1\n";
  }
}

std::string WriteRos1Bag(const std::string& dir, const std::string& compression) {
  const std::string bag = dir + "/" + compression + ".bag";
  const std::string command = "/usr/bin/python3 " UAVTRACK_SOURCE_DIR "/tests/fixtures/ros/write_ros1_bag.py " + bag +
                              " --source " + dir + "/source --compression " + compression;
  if (std::system(command.c_str()) != 0) std::abort();
  return bag;
}

// rosbag2's sqlite3 tables (rosbag2_storage_sqlite3, Humble) with kScans
// messages of a PointCloud2's size: the read cost is the blob's.
std::string WriteDb3(const std::string& dir, size_t message_size) {
  const std::string path = dir + "/bag_0.db3";
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) std::abort();
  const char* schema =
      "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
      " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL,"
      " data BLOB NOT NULL);"
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
      "INSERT INTO topics VALUES (1, '/livox/lidar', 'sensor_msgs/msg/PointCloud2', 'cdr', '');";
  if (sqlite3_exec(db, schema, nullptr, nullptr, nullptr) != SQLITE_OK) std::abort();
  sqlite3_stmt* insert = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO messages (topic_id, timestamp, data) VALUES (1, ?, ?)", -1, &insert, nullptr);
  std::vector<uint8_t> data(message_size);
  for (int k = 0; k < kScans; ++k) {
    for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i * 31 + k);
    sqlite3_bind_int64(insert, 1, kFirstNs + int64_t{k} * 100'000'000);
    sqlite3_bind_blob(insert, 2, data.data(), static_cast<int>(data.size()), SQLITE_STATIC);
    if (sqlite3_step(insert) != SQLITE_DONE) std::abort();
    sqlite3_reset(insert);
  }
  sqlite3_finalize(insert);
  sqlite3_close(db);
  return path;
}

struct BenchFiles {
  std::string dir, uncompressed, lz4, db3;
};

const BenchFiles& Files() {
  static const BenchFiles* files = [] {
    auto* f = new BenchFiles;
    f->dir = BenchTempDir();
    WriteSourceLog(f->dir + "/source");
    f->uncompressed = WriteRos1Bag(f->dir, "none");
    f->lz4 = WriteRos1Bag(f->dir, "lz4");
    f->db3 = WriteDb3(f->dir, 4 + 400'000 + 200);
    return f;
  }();
  return *files;
}

// The refs of the scans, then ReadMessage of scans 0, stride, 2 stride, ...
// (mod kScans). python3-rosbag's 768 kB chunks hold two of these scans:
// stride 1 decompresses a chunk every second read, stride 2 every read,
// stride 0 (always scan 0) never after the first.
void ReadScans(benchmark::State& state, const absl::StatusOr<std::unique_ptr<MessageStore>>& store, size_t stride) {
  if (!store.ok()) {
    state.SkipWithError(std::string(store.status().message()).c_str());
    return;
  }
  std::vector<MessageRef> refs;
  size_t lidar = 0;
  for (size_t t = 0; t < (*store)->topics().size(); ++t) {
    if ((*store)->topics()[t].name == "/livox/lidar") lidar = t;
  }
  const size_t topics[] = {lidar};
  (void)(*store)->ForEachMessage(topics, [&](const MessageRef& ref, absl::Span<const uint8_t>) {
    refs.push_back(ref);
    return absl::OkStatus();
  });
  if (refs.size() != kScans) state.SkipWithError("wrong scan count");
  std::vector<uint8_t> out;
  size_t i = 0;
  for (auto _ : state) {
    if (!(*store)->ReadMessage(refs[i % refs.size()], out).ok()) state.SkipWithError("read failed");
    i += stride;
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(out.size()));
}

void BM_Ros1ReadMessage_Uncompressed(benchmark::State& state) {
  ReadScans(state, OpenRos1Store(Files().uncompressed), 1);
}
BENCHMARK(BM_Ros1ReadMessage_Uncompressed)->Unit(benchmark::kMicrosecond);

void BM_Ros1ReadMessage_Lz4(benchmark::State& state) { ReadScans(state, OpenRos1Store(Files().lz4), 1); }
BENCHMARK(BM_Ros1ReadMessage_Lz4)->Unit(benchmark::kMicrosecond);

void BM_Ros1ReadMessage_Lz4_NewChunk(benchmark::State& state) { ReadScans(state, OpenRos1Store(Files().lz4), 2); }
BENCHMARK(BM_Ros1ReadMessage_Lz4_NewChunk)->Unit(benchmark::kMicrosecond);

void BM_Ros1ReadMessage_Lz4_SameScan(benchmark::State& state) { ReadScans(state, OpenRos1Store(Files().lz4), 0); }
BENCHMARK(BM_Ros1ReadMessage_Lz4_SameScan)->Unit(benchmark::kMicrosecond);

void BM_Db3ReadMessage(benchmark::State& state) { ReadScans(state, OpenRos2Bag(Files().db3), 1); }
BENCHMARK(BM_Db3ReadMessage)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavtrack::rosbag
BENCHMARK_MAIN();
