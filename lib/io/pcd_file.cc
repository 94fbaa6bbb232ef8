#include "lib/io/pcd_file.h"

#include <cstring>
#include <filesystem>
#include <fstream>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "lib/io/text_file.h"

namespace uavtrack::io {
namespace {

// Written rows copy a LidarPoint as the four float32 fields x y z intensity.
static_assert(sizeof(LidarPoint) == 4 * sizeof(float));

// More than 2^28 points is no LiDAR scan; refusing it bounds the memory.
constexpr int64_t kMaxPoints = int64_t{1} << 28;
constexpr size_t kMaxHeaderBytes = 1 << 16;

struct PcdField {
  std::string name;
  int size = 0;    // bytes of one element: 1, 2, 4 or 8
  char type = 0;   // 'I', 'U' or 'F'
  int count = 1;   // elements
  int offset = 0;  // bytes from the start of a point
};

enum class Encoding { kAscii, kBinary, kBinaryCompressed };

struct PcdHeader {
  std::vector<PcdField> fields;
  int64_t point_step = 0;
  int64_t points = 0;
  Encoding encoding = Encoding::kAscii;
  size_t body_offset = 0;  // first byte after the DATA line
};

// The header, checked in full: every field's SIZE/TYPE/COUNT, WIDTH x
// HEIGHT = POINTS, a known DATA encoding. The reader below is our own
// because PCL 1.13's PCDReader crashes on malformed headers and silently
// reads malformed ascii bodies as zeros.
absl::StatusOr<PcdHeader> ParseHeader(absl::string_view bytes) {
  auto bad = [](absl::string_view why) { return absl::InvalidArgumentError(why); };
  std::vector<std::string> names, sizes, types, counts;
  int64_t width = -1, height = 1, points = -1;
  std::string data;
  size_t at = 0;
  auto parse_count = [](absl::string_view text, int64_t* out) {
    return absl::SimpleAtoi(text, out) && *out >= 0;
  };
  while (data.empty()) {
    if (at >= bytes.size()) return bad("no DATA ascii, binary or binary_compressed line");
    const size_t end = bytes.find('\n', at);
    const absl::string_view line = bytes.substr(at, end == absl::string_view::npos ? absl::string_view::npos : end - at);
    at = end == absl::string_view::npos ? bytes.size() : end + 1;
    if (at > kMaxHeaderBytes) return bad("header too long");
    const std::vector<std::string> words =
        absl::StrSplit(absl::StripAsciiWhitespace(line), absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (words.empty() || words[0][0] == '#') continue;
    const std::string& key = words[0];
    const std::vector<std::string> rest(words.begin() + 1, words.end());
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") names = rest;
    else if (key == "SIZE") sizes = rest;
    else if (key == "TYPE") types = rest;
    else if (key == "COUNT") counts = rest;
    else if (key == "WIDTH") { if (rest.size() != 1 || !parse_count(rest[0], &width)) return bad("bad WIDTH"); }
    else if (key == "HEIGHT") { if (rest.size() != 1 || !parse_count(rest[0], &height)) return bad("bad HEIGHT"); }
    else if (key == "POINTS") { if (rest.size() != 1 || !parse_count(rest[0], &points)) return bad("bad POINTS"); }
    else if (key == "DATA") { if (rest.size() != 1) return bad("bad DATA"); data = rest[0]; }
    else return bad(absl::StrCat("unknown header line '", key, "'"));
  }
  PcdHeader h;
  h.body_offset = at;
  if (data == "ascii") h.encoding = Encoding::kAscii;
  else if (data == "binary") h.encoding = Encoding::kBinary;
  else if (data == "binary_compressed") h.encoding = Encoding::kBinaryCompressed;
  else return bad(absl::StrCat("DATA '", data, "' is not ascii, binary or binary_compressed"));
  if (names.empty() || sizes.size() != names.size() || types.size() != names.size() ||
      (!counts.empty() && counts.size() != names.size())) {
    return bad("FIELDS, SIZE, TYPE and COUNT must list the same number of entries");
  }
  for (size_t i = 0; i < names.size(); ++i) {
    PcdField f;
    f.name = names[i];
    int64_t size = 0, count = 1;
    if (!absl::SimpleAtoi(sizes[i], &size) || (size != 1 && size != 2 && size != 4 && size != 8)) {
      return bad(absl::StrCat("field '", f.name, "': SIZE must be 1, 2, 4 or 8"));
    }
    if (types[i] != "I" && types[i] != "U" && types[i] != "F") {
      return bad(absl::StrCat("field '", f.name, "': TYPE must be I, U or F"));
    }
    f.type = types[i][0];
    if (f.type == 'F' && size < 4) return bad(absl::StrCat("field '", f.name, "': F needs SIZE 4 or 8"));
    if (!counts.empty() && (!absl::SimpleAtoi(counts[i], &count) || count < 1 || count > 1 << 16)) {
      return bad(absl::StrCat("field '", f.name, "': bad COUNT"));
    }
    f.size = static_cast<int>(size);
    f.count = static_cast<int>(count);
    f.offset = static_cast<int>(h.point_step);
    h.point_step += size * count;
    h.fields.push_back(f);
  }
  if (width < 0) return bad("no WIDTH");
  if (height < 1 && width > 0) return bad("HEIGHT must be >= 1");
  if (width > kMaxPoints || height > kMaxPoints || width * height > kMaxPoints) return bad("too many points");
  if (points < 0) points = width * height;
  if (points != width * height) return bad("POINTS is not WIDTH x HEIGHT");
  h.points = points;
  return h;
}

// Parses one ascii value of `field` into its binary form at `out`, checking
// that it fits the declared type.
bool ParseAsciiValue(absl::string_view text, const PcdField& field, uint8_t* out) {
  if (field.type == 'F') {
    if (field.size == 4) {
      float v;
      if (!absl::SimpleAtof(text, &v)) return false;
      std::memcpy(out, &v, 4);
    } else {
      double v;
      if (!absl::SimpleAtod(text, &v)) return false;
      std::memcpy(out, &v, 8);
    }
    return true;
  }
  int64_t v = 0;
  uint64_t u = 0;
  const bool is_signed = field.type == 'I';
  if (is_signed ? !absl::SimpleAtoi(text, &v) : !absl::SimpleAtoi(text, &u)) return false;
  const int bits = 8 * field.size;
  if (is_signed && bits < 64 && (v < -(int64_t{1} << (bits - 1)) || v >= (int64_t{1} << (bits - 1)))) return false;
  if (!is_signed && bits < 64 && u >= (uint64_t{1} << bits)) return false;
  // Little-endian: the low bytes of the 64-bit value are the narrower type.
  std::memcpy(out, is_signed ? static_cast<const void*>(&v) : static_cast<const void*>(&u), field.size);
  return true;
}

// LZF decompression (Marc Lehmann's liblzf format, which PCL writes for
// binary_compressed): a control byte c < 32 copies the next c + 1 bytes; any
// other is a back reference of length (c >> 5) + 2 (+ the next byte when
// c >> 5 is 7) at distance ((c & 31) << 8) + the next byte + 1. Returns the
// bytes written, or 0 for input that does not decode into exactly `out`.
size_t LzfDecompress(absl::string_view in, uint8_t* out, size_t out_size) {
  size_t i = 0, o = 0;
  while (i < in.size()) {
    const unsigned c = static_cast<uint8_t>(in[i++]);
    if (c < 32) {
      const size_t run = c + 1;
      if (run > in.size() - i || run > out_size - o) return 0;
      std::memcpy(out + o, in.data() + i, run);
      i += run;
      o += run;
      continue;
    }
    size_t length = c >> 5;
    if (length == 7) {
      if (i >= in.size()) return 0;
      length += static_cast<uint8_t>(in[i++]);
    }
    length += 2;
    if (i >= in.size()) return 0;
    const size_t distance = ((c & 31u) << 8) + static_cast<uint8_t>(in[i++]) + 1;
    if (distance > o || length > out_size - o) return 0;
    // Byte by byte: a reference may overlap what it writes (a run).
    for (size_t k = 0; k < length; ++k, ++o) out[o] = out[o - distance];
  }
  return o;
}

// The points as rows of point_step bytes, whatever the file's encoding: a
// view of `body` itself when it is binary (no copy), else decoded into
// `storage`.
absl::StatusOr<const uint8_t*> DecodeBody(absl::string_view body, const PcdHeader& h, std::vector<uint8_t>* storage) {
  const size_t step = static_cast<size_t>(h.point_step);
  const size_t rows_bytes = static_cast<size_t>(h.points) * step;
  std::vector<uint8_t>& rows = *storage;
  switch (h.encoding) {
    case Encoding::kBinary:
      if (body.size() < rows_bytes) return absl::InvalidArgumentError("truncated point data");
      return reinterpret_cast<const uint8_t*>(body.data());
    case Encoding::kBinaryCompressed: {
      // uint32 compressed size, uint32 uncompressed size, then LZF data
      // holding each field's values for all points, field after field.
      if (h.points == 0) return rows.data();
      if (body.size() < 8) return absl::InvalidArgumentError("truncated compressed data");
      uint32_t compressed = 0, uncompressed = 0;
      std::memcpy(&compressed, body.data(), 4);
      std::memcpy(&uncompressed, body.data() + 4, 4);
      if (uncompressed != rows_bytes) {
        return absl::InvalidArgumentError("compressed data size does not match POINTS x point size");
      }
      if (compressed > body.size() - 8) return absl::InvalidArgumentError("truncated compressed data");
      std::vector<uint8_t> fields_major(rows_bytes);
      const size_t got = LzfDecompress(body.substr(8, compressed), fields_major.data(), rows_bytes);
      if (got != rows_bytes) return absl::InvalidArgumentError("corrupt compressed data");
      rows.resize(rows_bytes);
      size_t block = 0;
      for (const PcdField& f : h.fields) {
        const size_t bytes = static_cast<size_t>(f.size) * f.count;
        for (size_t i = 0; i < static_cast<size_t>(h.points); ++i) {
          std::memcpy(&rows[i * step + f.offset], &fields_major[block + i * bytes], bytes);
        }
        block += bytes * static_cast<size_t>(h.points);
      }
      return rows.data();
    }
    case Encoding::kAscii: {
      // Every value takes at least two bytes (a digit and a separator).
      int64_t values_per_point = 0;
      for (const PcdField& f : h.fields) values_per_point += f.count;
      if (static_cast<double>(h.points) * values_per_point * 2 > static_cast<double>(body.size()) + 1) {
        return absl::InvalidArgumentError("truncated point data");
      }
      rows.assign(rows_bytes, 0);
      int64_t point = 0;
      for (const absl::string_view line : absl::StrSplit(body, '\n')) {
        const std::vector<absl::string_view> values =
            absl::StrSplit(line, absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
        if (values.empty()) continue;
        if (point == h.points) return absl::InvalidArgumentError("more points than POINTS");
        if (static_cast<int64_t>(values.size()) != values_per_point) {
          return absl::InvalidArgumentError(absl::StrCat("point ", point, ": ", values.size(),
                                                         " values, expected ", values_per_point));
        }
        size_t v = 0;
        for (const PcdField& f : h.fields) {
          for (int e = 0; e < f.count; ++e, ++v) {
            if (!ParseAsciiValue(values[v], f, &rows[point * step + f.offset + e * f.size])) {
              return absl::InvalidArgumentError(absl::StrCat("point ", point, ": field '", f.name,
                                                             "': bad value '", values[v], "'"));
            }
          }
        }
        ++point;
      }
      if (point != h.points) return absl::InvalidArgumentError("truncated point data");
      return rows.data();
    }
  }
  return absl::InternalError("unknown encoding");
}

const PcdField* FindField(const PcdHeader& h, absl::string_view name) {
  for (const PcdField& f : h.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

double ReadAs(const PcdField& f, const uint8_t* p) {
  auto load = [p](auto v) {
    std::memcpy(&v, p, sizeof(v));
    return static_cast<double>(v);
  };
  switch (f.type) {
    case 'F': return f.size == 4 ? load(float{}) : load(double{});
    case 'I':
      switch (f.size) {
        case 1: return load(int8_t{});
        case 2: return load(int16_t{});
        case 4: return load(int32_t{});
        default: return load(int64_t{});
      }
    default:
      switch (f.size) {
        case 1: return load(uint8_t{});
        case 2: return load(uint16_t{});
        case 4: return load(uint32_t{});
        default: return load(uint64_t{});
      }
  }
}

bool IsFloat32At(const PcdField* f, int offset) {
  return f != nullptr && f->type == 'F' && f->size == 4 && f->count == 1 && f->offset == offset;
}

}  // namespace

absl::Status ReadPcdFile(const std::string& path, Scan* scan) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return absl::NotFoundError(absl::StrCat(path, ": no such file"));
  }
  absl::StatusOr<std::string> bytes = ReadTextFile(path);
  if (!bytes.ok()) return bytes.status();
  auto bad = [&](const absl::Status& s) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a readable PCD file: ", s.message()));
  };
  absl::StatusOr<PcdHeader> header = ParseHeader(*bytes);
  if (!header.ok()) return bad(header.status());
  const PcdField* axis[3] = {FindField(*header, "x"), FindField(*header, "y"), FindField(*header, "z")};
  for (const PcdField* f : axis) {
    if (f == nullptr) return absl::InvalidArgumentError(absl::StrCat(path, ": needs fields x, y and z"));
  }
  const PcdField* intensity = FindField(*header, "intensity");
  const PcdField* offset = FindField(*header, "offset_time");
  for (const PcdField* f : {axis[0], axis[1], axis[2], intensity, offset}) {
    if (f != nullptr && f->count != 1) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": field '", f->name, "' must have COUNT 1"));
    }
  }
  std::vector<uint8_t> storage;
  absl::StatusOr<const uint8_t*> rows =
      DecodeBody(absl::string_view(*bytes).substr(header->body_offset), *header, &storage);
  if (!rows.ok()) return bad(rows.status());

  const size_t n = static_cast<size_t>(header->points);
  scan->points.resize(n);
  scan->time_offset_ns.clear();
  if (offset != nullptr) scan->time_offset_ns.resize(n);
  // The layout this project writes, x y z intensity as float32 side by side
  // from offset 0, is a LidarPoint: copied as it is (the same values
  // ReadAs gives, a float32 being exact as a double and back).
  const bool as_lidar_points = IsFloat32At(axis[0], 0) && IsFloat32At(axis[1], 4) && IsFloat32At(axis[2], 8) &&
                               IsFloat32At(intensity, 12);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* row = *rows + i * header->point_step;
    LidarPoint& p = scan->points[i];
    if (as_lidar_points) {
      std::memcpy(&p, row, sizeof(LidarPoint));
    } else {
      p.x = static_cast<float>(ReadAs(*axis[0], row + axis[0]->offset));
      p.y = static_cast<float>(ReadAs(*axis[1], row + axis[1]->offset));
      p.z = static_cast<float>(ReadAs(*axis[2], row + axis[2]->offset));
      p.intensity = intensity ? static_cast<float>(ReadAs(*intensity, row + intensity->offset)) : 0.0f;
    }
    if (offset != nullptr) {
      const double t = ReadAs(*offset, row + offset->offset);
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
  // PCL's own header for these fields (pcl::PCDWriter::generateHeader).
  const size_t n = scan.points.size();
  std::string bytes = absl::StrCat("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n",
                                   with_offsets ? "FIELDS x y z intensity offset_time\nSIZE 4 4 4 4 4\n"
                                                  "TYPE F F F F U\nCOUNT 1 1 1 1 1\n"
                                                : "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
                                                  "COUNT 1 1 1 1\n",
                                   "WIDTH ", n, "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS ", n, "\nDATA binary\n");
  const size_t step = with_offsets ? 5 * 4 : 4 * 4;
  const size_t header = bytes.size();
  bytes.resize(header + n * step);
  for (size_t i = 0; i < n; ++i) {
    char* row = bytes.data() + header + i * step;
    std::memcpy(row, &scan.points[i], 4 * sizeof(float));  // little-endian hosts only, as PCL
    if (with_offsets) std::memcpy(row + 16, &scan.time_offset_ns[i], sizeof(uint32_t));
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return absl::PermissionDeniedError(absl::StrCat(path, ": cannot write"));
  return absl::OkStatus();
}

}  // namespace uavtrack::io
