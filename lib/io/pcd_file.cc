#include "lib/io/pcd_file.h"

#include <cstring>
#include <filesystem>
#include <fstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace uavtrack::io {
namespace {

// Written rows copy a LidarPoint as the four float32 fields x y z intensity.
static_assert(sizeof(LidarPoint) == 4 * sizeof(float));

using pcl::PCLPointField;

const PCLPointField* FindField(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (const PCLPointField& f : cloud.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

// Bytes of one element of a PCD datatype; 0 for an unknown type.
size_t ElementSize(uint8_t datatype) {
  switch (datatype) {
    case PCLPointField::INT8:
    case PCLPointField::UINT8:
      return 1;
    case PCLPointField::INT16:
    case PCLPointField::UINT16:
      return 2;
    case PCLPointField::INT32:
    case PCLPointField::UINT32:
    case PCLPointField::FLOAT32:
      return 4;
    case PCLPointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

template <typename T>
double Load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

double ReadAs(uint8_t datatype, const uint8_t* p) {
  switch (datatype) {
    case PCLPointField::INT8: return Load<int8_t>(p);
    case PCLPointField::UINT8: return Load<uint8_t>(p);
    case PCLPointField::INT16: return Load<int16_t>(p);
    case PCLPointField::UINT16: return Load<uint16_t>(p);
    case PCLPointField::INT32: return Load<int32_t>(p);
    case PCLPointField::UINT32: return Load<uint32_t>(p);
    case PCLPointField::FLOAT32: return Load<float>(p);
    default: return Load<double>(p);
  }
}

absl::Status CheckField(const std::string& path, const PCLPointField& f,
                        const pcl::PCLPointCloud2& cloud) {
  const size_t size = ElementSize(f.datatype);
  if (size == 0 || f.count < 1 || f.offset + size > cloud.point_step) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": field '", f.name, "' has an unsupported type or layout"));
  }
  return absl::OkStatus();
}


// PCL 1.13's PCDReader dereferences fields that a malformed header never
// declared (a plain text file crashes it), so a header is checked here, in
// full, before PCL sees the file.
absl::Status ValidateHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  constexpr size_t kMaxHeaderBytes = 1 << 16;
  auto bad = [&](absl::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a readable PCD file: ", why));
  };
  std::vector<std::string> fields, sizes, types, counts;
  int64_t width = -1, height = 1, points = -1;
  std::string data;
  std::string line;
  size_t header_bytes = 0;
  auto parse_count = [](absl::string_view text, int64_t* out) {
    return absl::SimpleAtoi(text, out) && *out >= 0;
  };
  while (data.empty() && std::getline(in, line)) {
    header_bytes += line.size() + 1;
    if (header_bytes > kMaxHeaderBytes) return bad("header too long");
    const std::vector<std::string> words =
        absl::StrSplit(absl::StripAsciiWhitespace(line), absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (words.empty() || words[0][0] == '#') continue;
    const std::string& key = words[0];
    const std::vector<std::string> rest(words.begin() + 1, words.end());
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") fields = rest;
    else if (key == "SIZE") sizes = rest;
    else if (key == "TYPE") types = rest;
    else if (key == "COUNT") counts = rest;
    else if (key == "WIDTH") { if (rest.size() != 1 || !parse_count(rest[0], &width)) return bad("bad WIDTH"); }
    else if (key == "HEIGHT") { if (rest.size() != 1 || !parse_count(rest[0], &height)) return bad("bad HEIGHT"); }
    else if (key == "POINTS") { if (rest.size() != 1 || !parse_count(rest[0], &points)) return bad("bad POINTS"); }
    else if (key == "DATA") { if (rest.size() != 1) return bad("bad DATA"); data = rest[0]; }
    else return bad(absl::StrCat("unknown header line '", key, "'"));
  }
  if (data != "ascii" && data != "binary" && data != "binary_compressed") {
    return bad("no DATA ascii, binary or binary_compressed line");
  }
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() ||
      (!counts.empty() && counts.size() != fields.size())) {
    return bad("FIELDS, SIZE, TYPE and COUNT must list the same number of entries");
  }
  int64_t point_step = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    int64_t size = 0, count = 1;
    if (!absl::SimpleAtoi(sizes[i], &size) || (size != 1 && size != 2 && size != 4 && size != 8)) {
      return bad(absl::StrCat("field '", fields[i], "': SIZE must be 1, 2, 4 or 8"));
    }
    const std::string& type = types[i];
    if (type != "I" && type != "U" && type != "F") {
      return bad(absl::StrCat("field '", fields[i], "': TYPE must be I, U or F"));
    }
    if (type == "F" && size < 4) return bad(absl::StrCat("field '", fields[i], "': F needs SIZE 4 or 8"));
    if (!counts.empty() && (!absl::SimpleAtoi(counts[i], &count) || count < 1 || count > 1 << 16)) {
      return bad(absl::StrCat("field '", fields[i], "': bad COUNT"));
    }
    point_step += size * count;
  }
  // More than 2^28 points is no LiDAR scan; refusing it bounds the memory.
  constexpr int64_t kMaxPoints = int64_t{1} << 28;
  if (width < 0) return bad("no WIDTH");
  if (height < 1 && width > 0) return bad("HEIGHT must be >= 1");
  if (width > kMaxPoints || height > kMaxPoints || width * height > kMaxPoints) return bad("too many points");
  if (points < 0) points = width * height;
  if (points != width * height) return bad("POINTS is not WIDTH x HEIGHT");
  if (data == "ascii") return absl::OkStatus();
  std::error_code ec;
  const int64_t file_size = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  if (ec) return bad("cannot stat");
  const int64_t body = file_size - static_cast<int64_t>(header_bytes);
  const int64_t needed = data == "binary" ? points * point_step : (points > 0 ? 8 : 0);
  if (body < needed) return bad("truncated point data");
  return absl::OkStatus();
}

}  // namespace

absl::Status ReadPcdFile(const std::string& path, Scan* scan) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return absl::NotFoundError(absl::StrCat(path, ": no such file"));
  }
  if (absl::Status header = ValidateHeader(path); !header.ok()) return header;
  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  int result = -1;
  try {
    result = reader.read(path, cloud);
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a readable PCD file: ", e.what()));
  }
  if (result < 0) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a readable PCD file"));
  }
  const PCLPointField* axis[3] = {FindField(cloud, "x"), FindField(cloud, "y"), FindField(cloud, "z")};
  for (const PCLPointField* f : axis) {
    if (f == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": needs fields x, y and z"));
    }
  }
  const PCLPointField* intensity = FindField(cloud, "intensity");
  const PCLPointField* offset = FindField(cloud, "offset_time");
  for (const PCLPointField* f : {axis[0], axis[1], axis[2], intensity, offset}) {
    if (f != nullptr) {
      if (absl::Status s = CheckField(path, *f, cloud); !s.ok()) return s;
    }
  }
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  if (cloud.data.size() < n * cloud.point_step) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": truncated point data"));
  }
  scan->points.resize(n);
  scan->time_offset_ns.clear();
  if (offset != nullptr) scan->time_offset_ns.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* row = cloud.data.data() + i * cloud.point_step;
    LidarPoint& p = scan->points[i];
    p.x = static_cast<float>(ReadAs(axis[0]->datatype, row + axis[0]->offset));
    p.y = static_cast<float>(ReadAs(axis[1]->datatype, row + axis[1]->offset));
    p.z = static_cast<float>(ReadAs(axis[2]->datatype, row + axis[2]->offset));
    p.intensity = intensity ? static_cast<float>(ReadAs(intensity->datatype, row + intensity->offset)) : 0.0f;
    if (offset != nullptr) {
      const double t = ReadAs(offset->datatype, row + offset->offset);
      if (!(t >= 0.0 && t <= 4294967295.0)) {
        return absl::InvalidArgumentError(absl::StrCat(
            path, ": point ", i, ": offset_time ", t, " is not a uint32 nanosecond offset"));
      }
      scan->time_offset_ns[i] = static_cast<uint32_t>(t);
    }
  }
  return absl::OkStatus();
}

absl::Status WritePcdFile(const std::string& path, const Scan& scan) {
  const bool with_offsets = !scan.time_offset_ns.empty();
  if (with_offsets && scan.time_offset_ns.size() != scan.points.size()) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": ", scan.time_offset_ns.size(), " time offsets for ", scan.points.size(), " points"));
  }
  pcl::PCLPointCloud2 cloud;
  uint32_t offset = 0;
  auto add_field = [&](const char* name, uint8_t type) {
    PCLPointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    cloud.fields.push_back(f);
    offset += 4;
  };
  add_field("x", PCLPointField::FLOAT32);
  add_field("y", PCLPointField::FLOAT32);
  add_field("z", PCLPointField::FLOAT32);
  add_field("intensity", PCLPointField::FLOAT32);
  if (with_offsets) add_field("offset_time", PCLPointField::UINT32);
  cloud.point_step = offset;
  cloud.width = static_cast<uint32_t>(scan.points.size());
  cloud.height = 1;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = false;  // points may be NaN; the detector drops and counts them
  cloud.data.resize(static_cast<size_t>(cloud.row_step));
  for (size_t i = 0; i < scan.points.size(); ++i) {
    uint8_t* row = cloud.data.data() + i * cloud.point_step;
    std::memcpy(row, &scan.points[i], 4 * sizeof(float));
    if (with_offsets) std::memcpy(row + 16, &scan.time_offset_ns[i], sizeof(uint32_t));
  }
  pcl::PCDWriter writer;
  int result = -1;
  try {
    result = writer.writeBinary(path, cloud);
  } catch (const std::exception& e) {
    return absl::PermissionDeniedError(absl::StrCat(path, ": cannot write: ", e.what()));
  }
  if (result != 0) return absl::PermissionDeniedError(absl::StrCat(path, ": cannot write"));
  return absl::OkStatus();
}

}  // namespace uavtrack::io
