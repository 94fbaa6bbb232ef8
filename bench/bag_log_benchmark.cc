// Reading one scan from a ROS recording the way the tools do: BagLog's
// ReadScan, i.e. the store's ReadMessage and the PointCloud2 decoding into a
// Scan, for a 20,000-point Mid-360-like frame (x y z intensity float32 and
// offset_time uint32, 400 kB) from
//   - a ROS 1 bag written by Debian's python3-rosbag
//     (tests/fixtures/ros/write_ros1_bag.py), uncompressed and lz4;
//   - an MCAP file of ROS 2 CDR messages written here (McapWriter, the CDR
//     bytes laid out below), uncompressed and zstd, one scan per chunk.
// Ten scans, read in turn; the files come from the page cache. The bar is
// 0.3 ms per scan. Figures: bench/README.md.
#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "lib/io/pcd_file.h"
#include "lib/mcap/mcap_writer.h"
#include "lib/rosbag/bag_log.h"
#include "lib/rosbag/open_store.h"

namespace uavtrack::rosbag {
namespace {

constexpr int kBagLogPoints = 20'000;
constexpr int kBagLogScans = 10;
constexpr int64_t kBagLogFirstNs = 1'700'000'000'000'000'000;

std::vector<Scan> RandomScans() {
  std::mt19937 rng(20'000);
  std::uniform_real_distribution<float> coordinate(-40.0f, 40.0f), intensity(0.0f, 255.0f);
  std::uniform_int_distribution<uint32_t> offset(0, 99'999'999);
  std::vector<Scan> scans(kBagLogScans);
  for (int k = 0; k < kBagLogScans; ++k) {
    scans[k].t_ns = kBagLogFirstNs + int64_t{k} * 100'000'000;
    for (int i = 0; i < kBagLogPoints; ++i) {
      scans[k].points.push_back({coordinate(rng), coordinate(rng), coordinate(rng), intensity(rng)});
      scans[k].time_offset_ns.push_back(offset(rng));
    }
  }
  return scans;
}

// The layout write_ros1_bag.py reads: scans.csv, binary PCDs, TUM poses.
void WriteSourceLog(const std::string& dir, const std::vector<Scan>& scans) {
  std::filesystem::create_directories(dir + "/scans");
  std::ofstream index(dir + "/scans.csv"), poses(dir + "/ego_poses.txt");
  std::ofstream(dir + "/ground_truth.csv") << "t_ns,target_id,x,y,z,visible\n";
  index << "index,t_ns,file\n";
  for (size_t k = 0; k < scans.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "scans/%06zu.pcd", k);
    if (!io::WritePcdFile(dir + "/" + name, scans[k]).ok()) std::abort();
    index << k << "," << scans[k].t_ns << "," << name << "\n";
    poses << "1700000000." << k << "00000000 0 0 0 0 0 0 1\n";
  }
}

// CDR (XCDR1, little-endian) writing: each primitive aligned to its size,
// relative to the byte after the 4-byte encapsulation header.
class CdrBytes {
 public:
  CdrBytes() : bytes_{0x00, 0x01, 0x00, 0x00} {}
  void U32(uint32_t v) { Put(&v, 4, 4); }
  void U8(uint8_t v) { Put(&v, 1, 1); }
  void String(const std::string& s) {
    U32(static_cast<uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  void Blob(const void* data, size_t size) {
    U32(static_cast<uint32_t>(size));
    const auto* p = static_cast<const uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
  }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  void Put(const void* v, size_t size, size_t align) {
    while ((bytes_.size() - 4) % align != 0) bytes_.push_back(0);
    const auto* p = static_cast<const uint8_t*>(v);
    bytes_.insert(bytes_.end(), p, p + size);
  }
  std::vector<uint8_t> bytes_;
};

// sensor_msgs/msg/PointCloud2 of one scan: x y z intensity (FLOAT32 = 7)
// and offset_time (UINT32 = 6), 20 bytes a point.
std::vector<uint8_t> PointCloud2Cdr(const Scan& scan) {
  CdrBytes cdr;
  cdr.U32(static_cast<uint32_t>(scan.t_ns / 1'000'000'000));
  cdr.U32(static_cast<uint32_t>(scan.t_ns % 1'000'000'000));
  cdr.String("livox_frame");
  cdr.U32(1);
  cdr.U32(static_cast<uint32_t>(scan.points.size()));
  const char* names[] = {"x", "y", "z", "intensity", "offset_time"};
  cdr.U32(5);
  for (uint32_t f = 0; f < 5; ++f) {
    cdr.String(names[f]);
    cdr.U32(4 * f);
    cdr.U8(f < 4 ? 7 : 6);
    cdr.U32(1);
  }
  cdr.U8(0);  // is_bigendian
  cdr.U32(20);
  cdr.U32(static_cast<uint32_t>(20 * scan.points.size()));
  std::vector<uint8_t> data(20 * scan.points.size());
  for (size_t i = 0; i < scan.points.size(); ++i) {
    std::memcpy(&data[20 * i], &scan.points[i], 16);
    std::memcpy(&data[20 * i + 16], &scan.time_offset_ns[i], 4);
  }
  cdr.Blob(data.data(), data.size());
  cdr.U8(1);  // is_dense
  return cdr.bytes();
}

std::string WriteMcap(const std::string& path, const std::vector<Scan>& scans, mcap::ChunkCompression compression) {
  mcap::WriterOptions options;
  options.compression = compression;
  options.chunk_size = 1;  // one scan per chunk: every read decompresses
  auto writer = mcap::McapWriter::Open(path, options);
  if (!writer.ok()) std::abort();
  // An empty ros2msg schema: the reader falls back to its built-in
  // definition of PointCloud2.
  const uint16_t schema = *(*writer)->AddSchema("sensor_msgs/msg/PointCloud2", "ros2msg", "");
  const uint16_t channel = *(*writer)->AddChannel(schema, "/livox/lidar", "cdr", {});
  for (const Scan& scan : scans) {
    const std::vector<uint8_t> bytes = PointCloud2Cdr(scan);
    const absl::string_view data(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    if (!(*writer)->WriteMessage(channel, scan.t_ns, scan.t_ns, data).ok()) std::abort();
  }
  if (!(*writer)->Close().ok()) std::abort();
  return path;
}

struct BagLogFiles {
  std::string ros1_none, ros1_lz4, mcap_none, mcap_zstd;
};

const BagLogFiles& Files() {
  static const BagLogFiles* files = [] {
    std::string dir = std::filesystem::temp_directory_path().string() + "/uavtrack_baglog_bench_XXXXXX";
    if (mkdtemp(dir.data()) == nullptr) std::abort();
    const std::vector<Scan> scans = RandomScans();
    WriteSourceLog(dir + "/source", scans);
    auto* f = new BagLogFiles;
    for (const char* compression : {"none", "lz4"}) {
      const std::string bag = dir + "/" + compression + ".bag";
      const std::string command = "/usr/bin/python3 " UAVTRACK_SOURCE_DIR "/tests/fixtures/ros/write_ros1_bag.py " +
                                  bag + " --source " + dir + "/source --compression " + compression;
      if (std::system(command.c_str()) != 0) std::abort();
      (std::string(compression) == "none" ? f->ros1_none : f->ros1_lz4) = bag;
    }
    f->mcap_none = WriteMcap(dir + "/none.mcap", scans, mcap::ChunkCompression::kNone);
    f->mcap_zstd = WriteMcap(dir + "/zstd.mcap", scans, mcap::ChunkCompression::kZstd);
    return f;
  }();
  return *files;
}

void ReadScans(benchmark::State& state, const std::string& path) {
  absl::StatusOr<std::unique_ptr<MessageStore>> store = OpenMessageStore(path);
  if (!store.ok()) return state.SkipWithError(std::string(store.status().message()).c_str());
  BagLogOptions options;
  options.fixed_pose = Pose{};
  absl::StatusOr<std::unique_ptr<BagLog>> log = BagLog::Open(*std::move(store), options);
  if (!log.ok()) return state.SkipWithError(std::string(log.status().message()).c_str());
  if ((*log)->size() != kBagLogScans) return state.SkipWithError("wrong scan count");
  size_t i = 0;
  for (auto _ : state) {
    absl::StatusOr<Scan> scan = (*log)->ReadScan(i++ % kBagLogScans);
    if (!scan.ok() || scan->points.size() != kBagLogPoints) state.SkipWithError("read failed");
    benchmark::DoNotOptimize(scan->points.data());
  }
}

void BM_BagLogReadScan_Ros1(benchmark::State& state) { ReadScans(state, Files().ros1_none); }
BENCHMARK(BM_BagLogReadScan_Ros1)->Unit(benchmark::kMicrosecond);
void BM_BagLogReadScan_Ros1Lz4(benchmark::State& state) { ReadScans(state, Files().ros1_lz4); }
BENCHMARK(BM_BagLogReadScan_Ros1Lz4)->Unit(benchmark::kMicrosecond);
void BM_BagLogReadScan_Mcap(benchmark::State& state) { ReadScans(state, Files().mcap_none); }
BENCHMARK(BM_BagLogReadScan_Mcap)->Unit(benchmark::kMicrosecond);
void BM_BagLogReadScan_McapZstd(benchmark::State& state) { ReadScans(state, Files().mcap_zstd); }
BENCHMARK(BM_BagLogReadScan_McapZstd)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavtrack::rosbag

BENCHMARK_MAIN();
