#include "lib/livox/lvx2_file.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/core/crc32.h"
#include "lib/livox/byte_order.h"
#include "lib/livox/packet.h"

namespace uavtrack::livox {
namespace {

// "LVX2 Specifications v1.0": block sizes and field offsets.
constexpr char kLvx2Signature[16] = "livox_tech";  // 10 characters, then zeros
constexpr uint8_t kLvx2VersionA = 2;
constexpr uint32_t kLvx2Magic = 0xAC0EA767;
constexpr uint64_t kPublicHeaderSize = 24;
constexpr uint64_t kPrivateHeaderSize = 5;
constexpr uint64_t kDeviceInfoSize = 63;
constexpr uint64_t kFrameHeaderSize = 24;
constexpr size_t kPackageHeaderSize = 27;
// Package header fields.
constexpr size_t kPkgVersion = 0;
constexpr size_t kPkgLidarId = 1;
constexpr size_t kPkgTimestampType = 6;
constexpr size_t kPkgTimestamp = 7;
constexpr size_t kPkgUdpCounter = 15;
constexpr size_t kPkgDataType = 17;
constexpr size_t kPkgLength = 18;
constexpr size_t kPkgFrameCounter = 22;
// A rebuilt datagram's length field is a u16 (docs/livox-mid360.md §2).
constexpr size_t kMaxPointBytes = std::numeric_limits<uint16_t>::max() - kHeaderSize;

using Lvx2Each = std::function<absl::Status(absl::Span<const uint8_t>)>;

// The file's bytes, in memory or read from disk piece by piece (a recording
// runs to gigabytes): one header or one package's points at a time.
class Lvx2Source {
 public:
  virtual ~Lvx2Source() = default;
  virtual uint64_t size() const = 0;
  // The n bytes at `offset`, offset + n <= size(); valid until the next call.
  virtual absl::StatusOr<absl::Span<const uint8_t>> At(uint64_t offset, size_t n) = 0;
};

class Lvx2MemorySource final : public Lvx2Source {
 public:
  explicit Lvx2MemorySource(absl::Span<const uint8_t> bytes) : bytes_(bytes) {}
  uint64_t size() const override { return bytes_.size(); }
  absl::StatusOr<absl::Span<const uint8_t>> At(uint64_t offset, size_t n) override {
    return bytes_.subspan(offset, n);
  }

 private:
  absl::Span<const uint8_t> bytes_;
};

class Lvx2DiskSource final : public Lvx2Source {
 public:
  Lvx2DiskSource(std::string path, std::FILE* file, uint64_t size)
      : path_(std::move(path)), file_(file, &std::fclose), size_(size) {}
  uint64_t size() const override { return size_; }
  absl::StatusOr<absl::Span<const uint8_t>> At(uint64_t offset, size_t n) override {
    buffer_.resize(n);
    if (fseeko(file_.get(), static_cast<off_t>(offset), SEEK_SET) != 0 ||
        std::fread(buffer_.data(), 1, n, file_.get()) != n) {
      return absl::DataLossError(absl::StrCat(path_, ": reading ", n, " bytes at byte ", offset, " failed"));
    }
    return absl::MakeConstSpan(buffer_);
  }

 private:
  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  uint64_t size_;
  std::vector<uint8_t> buffer_;
};

absl::Status Lvx2Cut(const std::string& name, const char* what, uint64_t offset, uint64_t need, uint64_t size) {
  return absl::DataLossError(absl::StrFormat("%s: %s at byte %d cut short: %d bytes, the file ends at byte %d", name,
                                             what, offset, need, size));
}

// The public and private headers; the frame duration and device count in
// *counts.
absl::Status ReadLvx2Headers(Lvx2Source& source, const std::string& name, Lvx2Counts* counts) {
  const uint64_t size = source.size();
  const uint64_t headers = kPublicHeaderSize + kPrivateHeaderSize;
  absl::StatusOr<absl::Span<const uint8_t>> head = source.At(0, static_cast<size_t>(std::min(size, headers)));
  if (!head.ok()) return head.status();
  const uint8_t* p = head->data();
  if (size < sizeof kLvx2Signature || std::memcmp(p, kLvx2Signature, sizeof kLvx2Signature) != 0) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": not an LVX2 file: no \"livox_tech\" signature at byte 0"));
  }
  if (size < headers) return Lvx2Cut(name, "the headers", 0, headers, size);
  if (p[16] != kLvx2VersionA) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: LVX version %d.%d.%d.%d at byte 16; this reads version 2",
                                                      name, p[16], p[17], p[18], p[19]));
  }
  if (LoadU32(p + 20) != kLvx2Magic) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: magic code 0x%08X at byte 20, LVX2's is 0xAC0EA767", name, LoadU32(p + 20)));
  }
  counts->frame_duration_ms = LoadU32(p + kPublicHeaderSize);
  counts->devices = p[kPublicHeaderSize + 4];
  return absl::OkStatus();
}

// Picks the device to read from the device-info records at byte 29.
absl::Status ChooseLvx2Device(Lvx2Source& source, const std::string& name, const Lvx2ReadOptions& options,
                              Lvx2Counts* counts) {
  const uint64_t start = kPublicHeaderSize + kPrivateHeaderSize;
  const uint64_t need = kDeviceInfoSize * static_cast<uint64_t>(counts->devices);
  if (source.size() < start + need) return Lvx2Cut(name, "the device info", start, need, source.size());
  absl::StatusOr<absl::Span<const uint8_t>> info = source.At(start, need);
  if (!info.ok()) return info.status();
  for (int i = 0; i < counts->devices; ++i) {
    const uint8_t* d = info->data() + kDeviceInfoSize * i;
    const uint32_t lidar_id = LoadU32(d + 32);
    const bool chosen = options.lidar_id ? *options.lidar_id == lidar_id : d[37] == kLvx2DeviceMid360;
    if (!chosen) continue;
    counts->lidar_id = lidar_id;
    counts->lidar_sn.assign(reinterpret_cast<const char*>(d), strnlen(reinterpret_cast<const char*>(d), 16));
    return absl::OkStatus();
  }
  const std::string wanted = options.lidar_id ? absl::StrCat("device with lidar_id ", *options.lidar_id)
                                              : std::string("Mid-360 (device type 9)");
  return absl::InvalidArgumentError(
      absl::StrCat(name, ": no ", wanted, " among its ", counts->devices, " devices (device info at byte 29)"));
}

// The wire datagram a package was cut from (see the header for the fields
// LVX2 does not keep).
std::vector<uint8_t> Lvx2PackageDatagram(const uint8_t* package, absl::Span<const uint8_t> points, size_t record) {
  std::vector<uint8_t> d(kHeaderSize + points.size(), 0);
  d[0] = package[kPkgVersion];
  StoreLe(&d[1], d.size(), 2);
  StoreLe(&d[3], kLvx2TimeInterval, 2);
  StoreLe(&d[5], points.size() / record, 2);
  std::memcpy(&d[7], package + kPkgUdpCounter, 2);
  d[9] = package[kPkgFrameCounter];
  d[10] = package[kPkgDataType];
  d[11] = package[kPkgTimestampType];
  std::memcpy(&d[28], package + kPkgTimestamp, 8);
  if (!points.empty()) std::memcpy(&d[kHeaderSize], points.data(), points.size());
  StoreLe(&d[24], uavtrack::Crc32(absl::MakeConstSpan(d).subspan(28)), 4);
  return d;
}

// One package at byte `offset`, its header already read: skipped and
// counted, or its points read, checked and handed on as a datagram. Points
// of a skipped package are never read.
absl::Status TakeLvx2Package(Lvx2Source& source, const uint8_t* package, uint64_t offset, const std::string& name,
                             const Lvx2Each& each, Lvx2Counts* counts) {
  ++counts->packages;
  if (LoadU32(package + kPkgLidarId) != counts->lidar_id) {
    ++counts->other_devices;
    return absl::OkStatus();
  }
  const uint8_t data_type = package[kPkgDataType];
  if (data_type == static_cast<uint8_t>(DataType::kImu)) {
    ++counts->imu;
    return absl::OkStatus();
  }
  if (data_type != static_cast<uint8_t>(DataType::kCartesianHigh) &&
      data_type != static_cast<uint8_t>(DataType::kCartesianLow)) {
    ++counts->other_data_types;
    return absl::OkStatus();
  }
  const size_t record = RecordSize(data_type);
  const uint32_t length = LoadU32(package + kPkgLength);
  if (length % record != 0) {
    return absl::DataLossError(absl::StrCat(name, ": package at byte ", offset, ": ", length,
                                            " bytes of points are not a whole number of ", record, "-byte points"));
  }
  if (length > kMaxPointBytes) {
    return absl::DataLossError(absl::StrCat(name, ": package at byte ", offset, ": ", length / record,
                                            " points, more than one Mid-360 datagram holds"));
  }
  absl::StatusOr<absl::Span<const uint8_t>> points = source.At(offset + kPackageHeaderSize, length);
  if (!points.ok()) return points.status();
  ++counts->datagrams;
  return each(Lvx2PackageDatagram(package, *points, record));
}

// The packages between `begin` (just after a frame header) and `end` (the
// next frame), read one at a time: a frame's size is whatever its header
// says, so it is never read whole.
absl::Status ReadLvx2Packages(Lvx2Source& source, uint64_t begin, uint64_t end, const std::string& name,
                              const Lvx2Each& each, Lvx2Counts* counts) {
  for (uint64_t at = begin; at < end;) {
    if (end - at < kPackageHeaderSize) {
      return absl::DataLossError(absl::StrCat(name, ": package header at byte ", at,
                                              " cut short by its frame's end at byte ", end));
    }
    absl::StatusOr<absl::Span<const uint8_t>> read = source.At(at, kPackageHeaderSize);
    if (!read.ok()) return read.status();
    uint8_t package[kPackageHeaderSize];  // a copy: the next read reuses the source's buffer
    std::memcpy(package, read->data(), kPackageHeaderSize);
    const uint32_t length = LoadU32(package + kPkgLength);
    if (length > end - at - kPackageHeaderSize) {
      return absl::DataLossError(absl::StrCat(name, ": package at byte ", at, ": ", length,
                                              " bytes of points run past its frame's end at byte ", end));
    }
    if (absl::Status s = TakeLvx2Package(source, package, at, name, each, counts); !s.ok()) return s;
    at += kPackageHeaderSize + length;
  }
  return absl::OkStatus();
}

// The frame at byte `offset`; its next frame's offset in *next.
absl::Status ReadLvx2Frame(Lvx2Source& source, uint64_t offset, const std::string& name, const Lvx2Each& each,
                           Lvx2Counts* counts, uint64_t* next) {
  const uint64_t size = source.size();
  if (size - offset < kFrameHeaderSize) return Lvx2Cut(name, "frame header", offset, kFrameHeaderSize, size);
  absl::StatusOr<absl::Span<const uint8_t>> header = source.At(offset, kFrameHeaderSize);
  if (!header.ok()) return header.status();
  // "long long" in the spec: printed signed, compared unsigned (a negative
  // offset is then past any file).
  const uint64_t current = LoadU64(header->data());
  *next = LoadU64(header->data() + 8);
  if (current != offset) {
    return absl::DataLossError(absl::StrCat(name, ": frame header at byte ", offset, " gives its offset as ",
                                            static_cast<int64_t>(current)));
  }
  if (*next < offset + kFrameHeaderSize || *next > size) {
    return absl::DataLossError(absl::StrCat(name, ": frame at byte ", offset, ": next frame offset ",
                                            static_cast<int64_t>(*next), " is outside the frame's end and the file's (",
                                            offset + kFrameHeaderSize, " .. ", size, ")"));
  }
  ++counts->frames;
  return ReadLvx2Packages(source, offset + kFrameHeaderSize, *next, name, each, counts);
}

absl::StatusOr<Lvx2Counts> ReadLvx2Source(Lvx2Source& source, const std::string& name, const Lvx2Each& each,
                                          const Lvx2ReadOptions& options) {
  Lvx2Counts counts;
  if (absl::Status s = ReadLvx2Headers(source, name, &counts); !s.ok()) return s;
  if (absl::Status s = ChooseLvx2Device(source, name, options, &counts); !s.ok()) return s;
  uint64_t offset = kPublicHeaderSize + kPrivateHeaderSize + kDeviceInfoSize * static_cast<uint64_t>(counts.devices);
  while (offset < source.size()) {
    uint64_t next = 0;
    if (absl::Status s = ReadLvx2Frame(source, offset, name, each, &counts, &next); !s.ok()) return s;
    offset = next;
  }
  return counts;
}

}  // namespace

bool IsLvx2File(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (f == nullptr) return false;
  uint8_t head[17] = {};
  if (std::fread(head, 1, sizeof head, f.get()) != sizeof head) return false;
  return std::memcmp(head, kLvx2Signature, sizeof kLvx2Signature) == 0 && head[16] == kLvx2VersionA;
}

std::string FormatLvx2Counts(const Lvx2Counts& c) {
  return absl::StrCat("LVX2: device ", c.lidar_id, " (SN ", c.lidar_sn, ") of ", c.devices, "; ", c.frames,
                      " frames, ", c.packages, " packages, ", c.datagrams, " datagrams; skipped: ", c.other_devices,
                      " of other devices, ", c.imu, " IMU, ", c.other_data_types, " of other data types");
}

absl::StatusOr<Lvx2Counts> ReadLvx2Datagrams(const std::string& path, const Lvx2Each& each,
                                             const Lvx2ReadOptions& options) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  off_t size = -1;
  if (fseeko(f, 0, SEEK_END) == 0) size = ftello(f);
  Lvx2DiskSource source(path, f, size < 0 ? 0 : static_cast<uint64_t>(size));
  if (size < 0) return absl::DataLossError(absl::StrCat(path, ": cannot tell its size"));
  return ReadLvx2Source(source, path, each, options);
}

absl::StatusOr<Lvx2Counts> ReadLvx2DatagramsFromBytes(absl::Span<const uint8_t> bytes, const std::string& name,
                                                      const Lvx2Each& each, const Lvx2ReadOptions& options) {
  Lvx2MemorySource source(bytes);
  return ReadLvx2Source(source, name, each, options);
}

}  // namespace uavtrack::livox
