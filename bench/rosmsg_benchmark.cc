// Decoding recorded ROS messages (lib/rosmsg): one 20,000-point scan, the
// size of a Mid-360 frame, as sensor_msgs/PointCloud2 in livox_ros_driver2's
// PointXYZRTLT layout (26 bytes a point, ~520 KB of data) and in a float64
// layout that takes the general per-field path, and as a livox CustomMsg,
// each in ROS 1 and in CDR, from bytes in memory; and the header stamp
// alone, which a bag reader takes from every message when it opens a bag.
// Each input is decoded once and checked before timing. Figures:
// bench/README.md.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "lib/rosmsg/decode.h"

namespace uavtrack::rosmsg {
namespace {

constexpr int kPoints = 20'000;
constexpr uint32_t kSec = 1'700'000'000, kNanosec = 5;

// A message body in ROS 1 (packed) or CDR (aligned from the byte after the
// 4-byte CDR_LE header, strings with their NUL).
class BenchWriter {
 public:
  explicit BenchWriter(Encoding encoding) : cdr_(encoding == Encoding::kCdr) {
    if (cdr_) bytes_ = {0, 1, 0, 0};
  }
  template <typename T>
  BenchWriter& Put(T value) {
    Align(sizeof(T));
    const auto* p = reinterpret_cast<const uint8_t*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
    return *this;
  }
  BenchWriter& Str(const std::string& s) {
    Put(static_cast<uint32_t>(s.size() + (cdr_ ? 1 : 0)));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    if (cdr_) bytes_.push_back(0);
    return *this;
  }
  BenchWriter& Header(const std::string& frame) {
    if (!cdr_) Put<uint32_t>(0);  // ROS 1 seq
    return Put(kSec).Put(kNanosec).Str(frame);
  }
  void Align(size_t n) {
    while (cdr_ && (bytes_.size() - 4) % n != 0) bytes_.push_back(0);
  }
  std::vector<uint8_t> bytes_;

 private:
  bool cdr_;
};

struct BenchPoint {
  float x, y, z, intensity;
  uint32_t offset_ns;
};

std::vector<BenchPoint> TwentyThousandPoints() {
  std::mt19937 rng(20'000);
  std::uniform_real_distribution<float> coordinate(-40.0f, 40.0f), intensity(0.0f, 255.0f);
  std::vector<BenchPoint> points;
  for (int i = 0; i < kPoints; ++i) {
    points.push_back({coordinate(rng), coordinate(rng), coordinate(rng), std::floor(intensity(rng)),
                      static_cast<uint32_t>(i * 5000)});
  }
  return points;
}

struct CloudField {
  const char* name;
  uint32_t offset;
  uint8_t datatype;  // sensor_msgs/PointField: 2 UINT8, 7 FLOAT32, 8 FLOAT64
};

std::vector<uint8_t> PointCloud2(Encoding encoding, bool float64_xyz) {
  const std::vector<CloudField> rtlt = {{"x", 0, 7},   {"y", 4, 7},    {"z", 8, 7},          {"intensity", 12, 7},
                                        {"tag", 16, 2}, {"line", 17, 2}, {"timestamp", 18, 8}};
  const std::vector<CloudField> f64 = {{"x", 0, 8}, {"y", 8, 8}, {"z", 16, 8}, {"intensity", 24, 7}, {"offset_time", 28, 6}};
  const std::vector<CloudField>& fields = float64_xyz ? f64 : rtlt;
  const uint32_t step = float64_xyz ? 32 : 26;
  BenchWriter w(encoding);
  w.Header("livox_frame").Put<uint32_t>(1).Put<uint32_t>(kPoints).Put(static_cast<uint32_t>(fields.size()));
  for (const CloudField& f : fields) w.Str(f.name).Put(f.offset).Put(f.datatype).Put<uint32_t>(1);
  w.Put<uint8_t>(0).Put(step).Put(step * kPoints).Put(step * kPoints);
  const int64_t stamp = int64_t{kSec} * 1'000'000'000 + kNanosec;
  for (const BenchPoint& p : TwentyThousandPoints()) {
    uint8_t point[32] = {};
    if (float64_xyz) {
      const double xyz[3] = {p.x, p.y, p.z};
      std::memcpy(point, xyz, 24);
      std::memcpy(point + 24, &p.intensity, 4);
      std::memcpy(point + 28, &p.offset_ns, 4);
    } else {
      const double timestamp = static_cast<double>(stamp + p.offset_ns);
      std::memcpy(point, &p, 16);
      std::memcpy(point + 18, &timestamp, 8);
    }
    w.bytes_.insert(w.bytes_.end(), point, point + step);
  }
  w.Put<uint8_t>(1);
  return w.bytes_;
}

std::vector<uint8_t> CustomMsg(Encoding encoding) {
  BenchWriter w(encoding);
  w.Header("livox_frame").Put(uint64_t{kSec} * 1'000'000'000 + kNanosec).Put<uint32_t>(kPoints);
  w.Put<uint8_t>(1).Put<uint8_t>(0).Put<uint8_t>(0).Put<uint8_t>(0).Put<uint32_t>(kPoints);
  for (const BenchPoint& p : TwentyThousandPoints()) {
    w.Put(p.offset_ns).Put(p.x).Put(p.y).Put(p.z);
    w.Put(static_cast<uint8_t>(p.intensity)).Put<uint8_t>(0x10).Put<uint8_t>(2);
  }
  return w.bytes_;
}

MessageSchema BuiltinSchema(const char* type, Encoding encoding) {
  absl::StatusOr<MessageSchema> schema = MessageSchema::Parse(type, "", encoding);
  if (!schema.ok()) std::abort();
  return *std::move(schema);
}

// Refuses to time a decoder that does not give the points back.
void CheckDecoded(const MessageSchema& schema, const std::vector<uint8_t>& bytes) {
  const absl::StatusOr<PointsMessage> m = DecodePoints(schema, bytes);
  const std::vector<BenchPoint> expected = TwentyThousandPoints();
  if (!m.ok() || m->scan.points.size() != expected.size() || m->scan.time_offset_ns.size() != expected.size()) {
    std::abort();
  }
  for (size_t i = 0; i < expected.size(); ++i) {
    const LidarPoint& p = m->scan.points[i];
    if (p.x != expected[i].x || p.z != expected[i].z || p.intensity != expected[i].intensity) std::abort();
    if (m->scan.time_offset_ns[i] + 256 < expected[i].offset_ns || m->scan.time_offset_ns[i] > expected[i].offset_ns + 256) {
      std::abort();
    }
  }
}

void DecodeEachTime(benchmark::State& state, const char* type, const std::vector<uint8_t>& bytes) {
  const Encoding encoding = state.range(0) == 0 ? Encoding::kRos1 : Encoding::kCdr;
  const MessageSchema schema = BuiltinSchema(type, encoding);
  CheckDecoded(schema, bytes);
  for (auto _ : state) {
    absl::StatusOr<PointsMessage> m = DecodePoints(schema, bytes);
    benchmark::DoNotOptimize(m);
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
  state.SetLabel(encoding == Encoding::kRos1 ? "ROS 1" : "CDR");
}

Encoding EncodingArg(const benchmark::State& state) {
  return state.range(0) == 0 ? Encoding::kRos1 : Encoding::kCdr;
}

void BM_PointCloud2Xyzrtlt(benchmark::State& state) {
  DecodeEachTime(state, "sensor_msgs/PointCloud2", PointCloud2(EncodingArg(state), false));
}
BENCHMARK(BM_PointCloud2Xyzrtlt)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_PointCloud2Float64(benchmark::State& state) {
  DecodeEachTime(state, "sensor_msgs/PointCloud2", PointCloud2(EncodingArg(state), true));
}
BENCHMARK(BM_PointCloud2Float64)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_LivoxCustomMsg(benchmark::State& state) {
  DecodeEachTime(state, "livox_ros_driver2/CustomMsg", CustomMsg(EncodingArg(state)));
}
BENCHMARK(BM_LivoxCustomMsg)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_HeaderStamp(benchmark::State& state) {
  const std::vector<uint8_t> bytes = PointCloud2(EncodingArg(state), false);
  const MessageSchema schema = BuiltinSchema("sensor_msgs/PointCloud2", EncodingArg(state));
  for (auto _ : state) {
    absl::StatusOr<int64_t> stamp = DecodeHeaderStampNs(schema, bytes);
    if (!stamp.ok()) state.SkipWithError("no stamp");
    benchmark::DoNotOptimize(stamp);
  }
  state.SetLabel(EncodingArg(state) == Encoding::kRos1 ? "ROS 1" : "CDR");
}
BENCHMARK(BM_HeaderStamp)->Arg(0)->Arg(1);

}  // namespace
}  // namespace uavtrack::rosmsg

BENCHMARK_MAIN();
