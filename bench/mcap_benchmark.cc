// Reading a LiDAR scan again from an MCAP file (lib/mcap/mcap_reader.h):
// one 20,000-point PointCloud2 message (16 bytes a point, x y z intensity:
// 320 kB), one message per chunk, as a Mid-360 recording with ~1 MiB chunks
// has, chunks uncompressed, zstd (level 3) and lz4. Two kinds of points:
// uniformly random within 40 m (the codecs' worst case: random mantissas)
// and the simulated Mid-360 returns of the fixture source log
// (tests/fixtures/ros/source_log/scans, x y z intensity offset_time,
// repeated to 320 kB), which compress as a recording does. ReadMessage is timed
// going from one chunk to the next (every read decompresses: a tool walking
// the scans in order) and on the same message twice (the cached chunk);
// also the CRC-32 of one chunk, which every decompression checks. The files
// are written once into a temporary directory by a minimal writer here (one
// Chunk per message, no summary) and read from the page cache.
// Figures: bench/README.md.
#include <benchmark/benchmark.h>
#include <lz4frame.h>
#include <stdlib.h>
#include <zstd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "lib/core/crc32.h"
#include "lib/mcap/mcap_format.h"
#include "lib/mcap/mcap_reader.h"

namespace uavtrack::mcap {
namespace {

constexpr int kPoints = 20'000;
constexpr int kScans = 8;

// Points of a Mid-360-like frame within 40 m, as float32 x y z intensity.
std::vector<uint8_t> ScanBytes(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coordinate(-40.0f, 40.0f), intensity(0.0f, 255.0f);
  std::vector<float> values;
  for (int i = 0; i < kPoints; ++i) {
    values.insert(values.end(), {coordinate(rng), coordinate(rng), coordinate(rng), intensity(rng)});
  }
  const auto* bytes = reinterpret_cast<const uint8_t*>(values.data());
  return std::vector<uint8_t>(bytes, bytes + values.size() * sizeof(float));
}

// The fixture scans' PCD bodies, one after another, cut to 320 kB.
std::vector<uint8_t> SimulatedScanBytes() {
  std::vector<uint8_t> out;
  const std::string dir = std::string(UAVTRACK_SOURCE_DIR) + "/tests/fixtures/ros/source_log/scans/";
  for (int k = 0; out.size() < kPoints * 16u; k = (k + 1) % 60) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.pcd", k);
    std::ifstream in(dir + name, std::ios::binary);
    const std::string pcd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t body = pcd.find("DATA binary\n");
    if (body == std::string::npos) std::abort();
    out.insert(out.end(), pcd.begin() + static_cast<long>(body + 12), pcd.end());
  }
  out.resize(kPoints * 16u);
  return out;
}

void Put(std::vector<uint8_t>& out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<uint8_t>(value >> (8 * i)));
}

void PutRecord(std::vector<uint8_t>& out, Opcode opcode, const std::vector<uint8_t>& content) {
  out.push_back(static_cast<uint8_t>(opcode));
  Put(out, content.size(), 8);
  out.insert(out.end(), content.begin(), content.end());
}

void PutString(std::vector<uint8_t>& out, const std::string& s) {
  Put(out, s.size(), 4);
  out.insert(out.end(), s.begin(), s.end());
}

std::vector<uint8_t> Compress(const std::string& compression, const std::vector<uint8_t>& records) {
  std::vector<uint8_t> out;
  if (compression == "zstd") {
    out.resize(ZSTD_compressBound(records.size()));
    out.resize(ZSTD_compress(out.data(), out.size(), records.data(), records.size(), 3));
  } else if (compression == "lz4") {
    out.resize(LZ4F_compressFrameBound(records.size(), nullptr));
    out.resize(LZ4F_compressFrame(out.data(), out.size(), records.data(), records.size(), nullptr));
  } else {
    out = records;
  }
  return out;
}

// Magic, Header, Schema, Channel, one Chunk per scan, Data End, Footer, magic.
std::string WriteBenchFile(const std::string& compression, bool simulated) {
  std::vector<uint8_t> file(kMagic, kMagic + kMagicSize), content;
  PutString(content, "ros2");
  PutString(content, "uavtrack mcap_benchmark");
  PutRecord(file, Opcode::kHeader, content);
  content.clear();
  Put(content, 1, 2);
  PutString(content, "sensor_msgs/msg/PointCloud2");
  PutString(content, "ros2msg");
  PutString(content, "");
  PutRecord(file, Opcode::kSchema, content);
  content.clear();
  Put(content, 1, 2);
  Put(content, 1, 2);
  PutString(content, "/livox/lidar");
  PutString(content, "cdr");
  Put(content, 0, 4);
  PutRecord(file, Opcode::kChannel, content);
  for (int k = 0; k < kScans; ++k) {
    std::vector<uint8_t> message, records;
    Put(message, 1, 2);
    Put(message, static_cast<uint64_t>(k), 4);
    Put(message, 1'700'000'000'000'000'000ull + k * 100'000'000ull, 8);
    Put(message, 1'700'000'000'000'000'000ull + k * 100'000'000ull, 8);
    const std::vector<uint8_t> points = simulated ? SimulatedScanBytes() : ScanBytes(static_cast<uint32_t>(k));
    message.insert(message.end(), points.begin(), points.end());
    PutRecord(records, Opcode::kMessage, message);
    const std::vector<uint8_t> stored = Compress(compression, records);
    content.clear();
    Put(content, 1'700'000'000'000'000'000ull + k * 100'000'000ull, 8);
    Put(content, 1'700'000'000'000'000'000ull + k * 100'000'000ull, 8);
    Put(content, records.size(), 8);
    Put(content, Crc32(records), 4);
    PutString(content, compression);
    Put(content, stored.size(), 8);
    content.insert(content.end(), stored.begin(), stored.end());
    PutRecord(file, Opcode::kChunk, content);
  }
  PutRecord(file, Opcode::kDataEnd, {0, 0, 0, 0});
  content.assign(20, 0);
  PutRecord(file, Opcode::kFooter, content);
  file.insert(file.end(), kMagic, kMagic + kMagicSize);
  std::string pattern = std::filesystem::temp_directory_path().string() + "/uavtrack_mcap_bench_XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) std::abort();
  const std::string path = pattern + "/scans_" + (compression.empty() ? "none" : compression) + ".mcap";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(file.data()),
                                              static_cast<std::streamsize>(file.size()));
  return path;
}

struct BenchFile {
  std::unique_ptr<McapReader> reader;
  std::vector<MessageLocation> locations;
  uint64_t file_bytes = 0;
};

BenchFile OpenBenchFile(const std::string& compression, bool simulated) {
  BenchFile f;
  const std::string path = WriteBenchFile(compression, simulated);
  f.file_bytes = std::filesystem::file_size(path);
  f.reader = *McapReader::Open(path);
  if (!f.reader->damage().ok()) std::abort();
  const uint16_t channel = 1;
  if (!f.reader->ForEachMessage({&channel, 1}, [&](const MessageView& m) {
         f.locations.push_back(m.location);
         return absl::OkStatus();
       }).ok() ||
      f.locations.size() != kScans) {
    std::abort();
  }
  return f;
}

const char* kCompressions[] = {"", "zstd", "lz4"};

// Each read is of the next chunk: nothing cached. Arguments: compression
// (none, zstd, lz4), points (0 random, 1 simulated).
void BM_ReReadScanNextChunk(benchmark::State& state) {
  const std::string compression = kCompressions[state.range(0)];
  BenchFile f = OpenBenchFile(compression, state.range(1) == 1);
  std::vector<uint8_t> out;
  size_t i = 0;
  for (auto _ : state) {
    if (!f.reader->ReadMessage(f.locations[i++ % kScans], out).ok()) std::abort();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel(absl::StrCat(compression.empty() ? "none" : compression,
                              state.range(1) == 1 ? ", simulated" : ", random", ", ", f.file_bytes / kScans,
                              " B/scan in the file"));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * kPoints * 16);
}
BENCHMARK(BM_ReReadScanNextChunk)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

// The same message again: its chunk is the cached one.
void BM_ReReadScanSameChunk(benchmark::State& state) {
  const std::string compression = kCompressions[state.range(0)];
  BenchFile f = OpenBenchFile(compression, false);
  std::vector<uint8_t> out;
  for (auto _ : state) {
    if (!f.reader->ReadMessage(f.locations[3], out).ok()) std::abort();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel(compression.empty() ? "none" : compression);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * kPoints * 16);
}
BENCHMARK(BM_ReReadScanSameChunk)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_Crc32OfOneChunk(benchmark::State& state) {
  const std::vector<uint8_t> bytes = ScanBytes(1);
  for (auto _ : state) benchmark::DoNotOptimize(Crc32(bytes));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_Crc32OfOneChunk)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavtrack::mcap

BENCHMARK_MAIN();
