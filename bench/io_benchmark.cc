// Reading recorded scans (lib/io): one 20,000-point scan, the size of a
// Mid-360 frame at its 200,000 points/s, from the binary PCD files the log
// writer makes, from an ASCII PCD file of the same points, and through
// RecordedLog::ReadScan. The files are written once into a temporary
// directory and read from the page cache, so the figures are parsing and
// copying, not the disk. Figures: bench/README.md.
#include <benchmark/benchmark.h>

#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "lib/core/pose.h"
#include "lib/io/pcd_file.h"
#include "lib/io/recorded_log.h"

namespace uavtrack::io {
namespace {

constexpr int kPoints = 20'000;

// A Mid-360-like frame: points within 40 m, intensities 0-255, offsets
// spread over the 100 ms frame.
Scan TwentyThousandPoints() {
  std::mt19937 rng(20'000);
  std::uniform_real_distribution<float> coordinate(-40.0f, 40.0f), intensity(0.0f, 255.0f);
  std::uniform_int_distribution<uint32_t> offset(0, 99'999'999);
  Scan scan;
  scan.t_ns = 1'700'000'000'000'000'000;
  for (int i = 0; i < kPoints; ++i) {
    scan.points.push_back({coordinate(rng), coordinate(rng), coordinate(rng), intensity(rng)});
    scan.time_offset_ns.push_back(offset(rng));
  }
  return scan;
}

// The same points as PCL writes an ASCII file.
void WriteAsciiPcd(const std::string& path, const Scan& scan) {
  std::ofstream out(path);
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
         "FIELDS x y z intensity offset_time\nSIZE 4 4 4 4 4\nTYPE F F F F U\nCOUNT 1 1 1 1 1\n"
      << "WIDTH " << scan.points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
      << scan.points.size() << "\nDATA ascii\n";
  char line[160];
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    std::snprintf(line, sizeof(line), "%.9g %.9g %.9g %.9g %u\n", p.x, p.y, p.z, p.intensity,
                  scan.time_offset_ns[i]);
    out << line;
  }
}

std::string TempDir() {
  std::string pattern = std::filesystem::temp_directory_path().string() + "/uavtrack_io_bench_XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) std::abort();
  return pattern;
}

void ReadEachTime(benchmark::State& state, const std::string& path) {
  Scan scan;
  for (auto _ : state) {
    if (!ReadPcdFile(path, &scan).ok()) state.SkipWithError("read failed");
    benchmark::DoNotOptimize(scan.points.data());
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

void BM_ReadBinaryPcd(benchmark::State& state) {
  const std::string dir = TempDir();
  if (!WritePcdFile(dir + "/scan.pcd", TwentyThousandPoints()).ok()) std::abort();
  ReadEachTime(state, dir + "/scan.pcd");
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ReadBinaryPcd)->Unit(benchmark::kMicrosecond);

void BM_ReadAsciiPcd(benchmark::State& state) {
  const std::string dir = TempDir();
  WriteAsciiPcd(dir + "/scan.pcd", TwentyThousandPoints());
  ReadEachTime(state, dir + "/scan.pcd");
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ReadAsciiPcd)->Unit(benchmark::kMicrosecond);

// A ten-scan log, read scan by scan as the tools and the replay do.
void BM_RecordedLogReadScan(benchmark::State& state) {
  const std::string dir = TempDir() + "/log";
  const Scan scan = TwentyThousandPoints();
  {
    RecordedLogWriter::Options options;
    options.with_ground_truth = false;
    auto writer = RecordedLogWriter::Create(dir, options);
    if (!writer.ok()) std::abort();
    for (int k = 0; k < 10; ++k) {
      Scan s = scan;
      s.t_ns += k * 100'000'000;
      if (!writer->Add(s, Pose{}, {}).ok()) std::abort();
    }
    if (!writer->Finish().ok()) std::abort();
  }
  auto log = RecordedLog::Open(dir);
  if (!log.ok()) std::abort();
  size_t i = 0;
  for (auto _ : state) {
    auto s = log->ReadScan(i++ % log->size());
    if (!s.ok()) state.SkipWithError("read failed");
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
}
BENCHMARK(BM_RecordedLogReadScan)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavtrack::io

BENCHMARK_MAIN();
