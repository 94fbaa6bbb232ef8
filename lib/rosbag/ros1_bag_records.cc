// The walk that ros1_bag_records.h describes: record headers read from the
// file with pread and parsed, each top-level record and then the index
// checked, and index entries and message records checked against the chunks
// found.
#include "lib/rosbag/ros1_bag_records.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <functional>
#include <string_view>
#include <vector>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"

namespace uavtrack::rosbag {
namespace {

constexpr std::string_view kRos1VersionLine = "#ROSBAG V2.0\n";
constexpr uint8_t kRos1OpMessageData = 0x02;
constexpr uint8_t kRos1OpFileHeader = 0x03;
constexpr uint8_t kRos1OpIndexData = 0x04;
constexpr uint8_t kRos1OpChunk = 0x05;
constexpr uint8_t kRos1OpChunkInfo = 0x06;
constexpr uint8_t kRos1OpConnection = 0x07;

using Ros1Fields = std::map<std::string, std::string, std::less<>>;

bool Ros1ReadAt(int fd, uint64_t at, void* out, size_t n) {
  auto* p = static_cast<char*>(out);
  while (n > 0) {
    const ssize_t got = ::pread(fd, p, n, static_cast<off_t>(at));
    if (got <= 0) return false;
    p += got;
    at += static_cast<uint64_t>(got);
    n -= static_cast<size_t>(got);
  }
  return true;
}

// A header is a run of fields, each a little-endian uint32 length and then
// "name=value" (Bags/Format/2.0, "Headers"). False when malformed.
bool ParseRos1Header(std::string_view header, Ros1Fields* fields) {
  while (!header.empty()) {
    uint32_t length = 0;
    if (header.size() < 4) return false;
    std::memcpy(&length, header.data(), 4);
    header.remove_prefix(4);
    if (length > header.size()) return false;
    const std::string_view field = header.substr(0, length);
    header.remove_prefix(length);
    const size_t equals = field.find('=');
    if (equals == std::string_view::npos) return false;
    (*fields)[std::string(field.substr(0, equals))] = std::string(field.substr(equals + 1));
  }
  return true;
}

// A fixed-size little-endian field; false when missing or of another size.
template <typename T>
bool Ros1Field(const Ros1Fields& fields, std::string_view name, T* value) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != sizeof(T)) return false;
  std::memcpy(value, it->second.data(), sizeof(T));
  return true;
}

struct Ros1Record {
  uint64_t pos = 0;
  uint8_t op = 0;
  Ros1Fields fields;
  uint32_t data_len = 0;
  uint64_t data_pos = 0;
  uint64_t next = 0;
};

// The record at `pos` of a region ending at `end` (the file, or a chunk's
// data at file offset `base`); `where` names it in errors.
absl::StatusOr<Ros1Record> ReadRos1Record(int fd, uint64_t pos, uint64_t end, const std::string& where) {
  Ros1Record r;
  r.pos = pos;
  uint32_t header_len = 0;
  if (end - pos < 8 || !Ros1ReadAt(fd, pos, &header_len, 4) || header_len > end - pos - 8) {
    return absl::DataLossError(absl::StrCat(where, ": record at offset ", pos, " runs past the end (", end, ")"));
  }
  std::string header(header_len, '\0');
  if (!Ros1ReadAt(fd, pos + 4, header.data(), header_len) || !ParseRos1Header(header, &r.fields) ||
      !Ros1Field(r.fields, "op", &r.op)) {
    return absl::DataLossError(absl::StrCat(where, ": record at offset ", pos, ": malformed header"));
  }
  r.data_pos = pos + 4 + header_len + 4;
  if (!Ros1ReadAt(fd, r.data_pos - 4, &r.data_len, 4) || r.data_len > end - r.data_pos) {
    return absl::DataLossError(absl::StrCat(where, ": record at offset ", pos, " (op ", int{r.op},
                                            ") runs past the end (", end, ")"));
  }
  r.next = r.data_pos + r.data_len;
  return r;
}

bool HasRos1VersionLine(int fd) {
  char line[kRos1VersionLine.size()];
  return Ros1ReadAt(fd, 0, line, sizeof line) && std::string_view(line, sizeof line) == kRos1VersionLine;
}


// What the walk over the top-level records collects, to check the index
// against the records once all are seen.
struct Ros1Walk {
  uint64_t index_pos = 0;
  uint32_t connection_count = 0;
  uint32_t chunk_count = 0;
  bool index_pos_is_record = false;
  uint64_t records_from_index = 0;
  std::vector<uint64_t> chunk_info_positions;
  std::vector<uint32_t> indexed_connections;
  std::vector<uint32_t> connections;
};

absl::Status CheckRos1FileHeader(const Ros1Record& r, const std::string& path, Ros1Walk* walk) {
  if (r.op != kRos1OpFileHeader || !Ros1Field(r.fields, "index_pos", &walk->index_pos) ||
      !Ros1Field(r.fields, "conn_count", &walk->connection_count) ||
      !Ros1Field(r.fields, "chunk_count", &walk->chunk_count)) {
    return absl::DataLossError(absl::StrCat(path, ": no bag file header record at offset ", r.pos));
  }
  if (const auto e = r.fields.find("encryptor"); e != r.fields.end() && !e->second.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": encrypted ROS 1 bag (", e->second, ") not supported"));
  }
  if (walk->index_pos == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": unindexed ROS 1 bag (recording not closed); `rosbag reindex` repairs it"));
  }
  return absl::OkStatus();
}

// A connection record's data is the connection header, in the header
// format (Bags/Format/2.0, "Connection"); librosbag parses it with
// ros::Header::parse, which trusts the field lengths.
bool Ros1ConnectionHeaderWellFormed(int fd, const Ros1Record& r) {
  std::string header(r.data_len, '\0');
  Ros1Fields fields;
  return Ros1ReadAt(fd, r.data_pos, header.data(), r.data_len) && ParseRos1Header(header, &fields);
}

absl::Status AddRos1Record(int fd, const Ros1Record& r, const std::string& path, Ros1Walk* walk,
                           Ros1Layout* layout) {
  const std::string at = absl::StrCat(path, ": record at offset ", r.pos);
  uint32_t count = 0, version = 0, connection = 0;
  if (r.pos == walk->index_pos) walk->index_pos_is_record = true;
  if (r.pos >= walk->index_pos) ++walk->records_from_index;
  switch (r.op) {
    case kRos1OpChunk: {
      Ros1Chunk chunk;
      const auto compression = r.fields.find("compression");
      if (compression == r.fields.end() || !Ros1Field(r.fields, "size", &chunk.size)) {
        return absl::DataLossError(absl::StrCat(at, ": chunk without compression or size"));
      }
      if (compression->second != "none" && compression->second != "bz2" && compression->second != "lz4") {
        return absl::InvalidArgumentError(absl::StrCat(at, ": chunk compression '", compression->second,
                                                       "' (none, bz2 and lz4 are read)"));
      }
      chunk.uncompressed = compression->second == "none";
      if (chunk.uncompressed && chunk.size != r.data_len) {
        return absl::DataLossError(absl::StrCat(at, ": uncompressed chunk of ", r.data_len, " bytes says ", chunk.size));
      }
      chunk.data_pos = r.data_pos;
      chunk.data_len = r.data_len;
      chunk.compression = compression->second;
      layout->chunks[r.pos] = chunk;
      return absl::OkStatus();
    }
    case kRos1OpIndexData:
      if (!Ros1Field(r.fields, "ver", &version) || version != 1 || !Ros1Field(r.fields, "conn", &connection) ||
          !Ros1Field(r.fields, "count", &count) || uint64_t{count} * 12 != r.data_len) {
        return absl::DataLossError(absl::StrCat(at, ": malformed index data record"));
      }
      walk->indexed_connections.push_back(connection);
      return absl::OkStatus();
    case kRos1OpChunkInfo: {
      uint64_t chunk_pos = 0;
      if (!Ros1Field(r.fields, "ver", &version) || version != 1 || !Ros1Field(r.fields, "chunk_pos", &chunk_pos) ||
          !Ros1Field(r.fields, "count", &count) || uint64_t{count} * 8 != r.data_len) {
        return absl::DataLossError(absl::StrCat(at, ": malformed chunk info record"));
      }
      walk->chunk_info_positions.push_back(chunk_pos);
      return absl::OkStatus();
    }
    case kRos1OpConnection:
      if (!Ros1Field(r.fields, "conn", &connection) || !Ros1ConnectionHeaderWellFormed(fd, r)) {
        return absl::DataLossError(absl::StrCat(at, ": malformed connection record"));
      }
      walk->connections.push_back(connection);
      return absl::OkStatus();
    default:
      return absl::OkStatus();  // message data outside chunks; unknown ops are skipped, as librosbag does
  }
}

absl::Status CheckRos1Index(const Ros1Walk& walk, const Ros1Layout& layout, const std::string& path) {
  if (!walk.index_pos_is_record) {
    return absl::DataLossError(absl::StrCat(path, ": the index position ", walk.index_pos,
                                            " is no record (bag cut short?)"));
  }
  if (walk.records_from_index < uint64_t{walk.connection_count} + walk.chunk_count ||
      walk.chunk_info_positions.size() != walk.chunk_count) {
    return absl::DataLossError(absl::StrCat(path, ": the index at offset ", walk.index_pos, " names ",
                                            walk.connection_count, " connections and ", walk.chunk_count,
                                            " chunks; the file has ", walk.chunk_info_positions.size(),
                                            " chunk info records"));
  }
  for (uint64_t chunk_pos : walk.chunk_info_positions) {
    if (layout.chunks.count(chunk_pos) == 0) {
      return absl::DataLossError(absl::StrCat(path, ": chunk info names offset ", chunk_pos, ", no chunk record"));
    }
  }
  for (uint32_t connection : walk.indexed_connections) {
    if (std::find(walk.connections.begin(), walk.connections.end(), connection) == walk.connections.end()) {
      return absl::DataLossError(absl::StrCat(path, ": index data for connection ", connection,
                                              ", which has no connection record"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

bool HasRos1VersionLine(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool yes = HasRos1VersionLine(fd);
  ::close(fd);
  return yes;
}

absl::StatusOr<Ros1Layout> ReadRos1Layout(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return absl::NotFoundError(absl::StrCat(path, ": cannot open: ", std::strerror(errno)));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  const off_t end = ::lseek(fd, 0, SEEK_END);
  if (end < 0 || !HasRos1VersionLine(fd)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a ROS 1 bag (no \"#ROSBAG V2.0\" line)"));
  }
  const uint64_t size = static_cast<uint64_t>(end);
  Ros1Walk walk;
  Ros1Layout layout;
  UAVTRACK_ASSIGN_OR_RETURN(Ros1Record header, ReadRos1Record(fd, kRos1VersionLine.size(), size, path));
  UAVTRACK_RETURN_IF_ERROR(CheckRos1FileHeader(header, path, &walk));
  if (walk.index_pos >= size) {
    return absl::DataLossError(absl::StrCat(path, ": the index at offset ", walk.index_pos, " is past the end (",
                                            size, " bytes): bag cut short"));
  }
  for (uint64_t pos = header.next; pos < size;) {
    UAVTRACK_ASSIGN_OR_RETURN(Ros1Record r, ReadRos1Record(fd, pos, size, path));
    UAVTRACK_RETURN_IF_ERROR(AddRos1Record(fd, r, path, &walk, &layout));
    pos = r.next;
  }
  UAVTRACK_RETURN_IF_ERROR(CheckRos1Index(walk, layout, path));
  return layout;
}

// An index entry must point inside its chunk, room for a record's lengths.
absl::Status CheckRos1IndexEntry(const Ros1Layout& layout, uint64_t chunk_pos, uint32_t offset,
                                 const std::string& path) {
  const auto chunk = layout.chunks.find(chunk_pos);
  if (chunk == layout.chunks.end() || uint64_t{offset} + 8 > chunk->second.size) {
    return absl::DataLossError(absl::StrCat(path, ": index entry at chunk offset ", chunk_pos, " + ", offset,
                                            " is outside every chunk"));
  }
  return absl::OkStatus();
}

// In an uncompressed chunk the message record is checked on the file before
// librosbag reads it; a compressed chunk's records are only in librosbag's
// buffer, out of reach (they are trusted).
absl::Status CheckRos1MessageRecord(const Ros1Layout& layout, int fd, uint64_t chunk_pos, uint32_t offset,
                                    const std::string& where) {
  const Ros1Chunk& chunk = layout.chunks.at(chunk_pos);
  if (!chunk.uncompressed) return absl::OkStatus();
  UAVTRACK_ASSIGN_OR_RETURN(Ros1Record r,
                            ReadRos1Record(fd, chunk.data_pos + offset, chunk.data_pos + chunk.size, where));
  if (r.op != kRos1OpMessageData) {
    return absl::DataLossError(absl::StrCat(where, ": op ", int{r.op}, " where a message record should be"));
  }
  return absl::OkStatus();
}

absl::StatusOr<absl::Span<const uint8_t>> Ros1MessageDataInChunk(absl::Span<const uint8_t> chunk, uint32_t offset,
                                                                 uint32_t connection, const std::string& where) {
  // A record: header length, header, data length, data (Bags/Format/2.0).
  auto u32_at = [&](uint64_t at, uint32_t* v) {
    if (at + 4 > chunk.size()) return false;
    std::memcpy(v, chunk.data() + at, 4);
    return true;
  };
  uint32_t header_len = 0;
  uint32_t data_len = 0;
  const uint64_t header_at = uint64_t{offset} + 4;
  if (!u32_at(offset, &header_len) || !u32_at(header_at + header_len, &data_len) ||
      header_at + header_len + 4 + data_len > chunk.size()) {
    return absl::DataLossError(absl::StrCat(where, ": message record at chunk offset ", offset,
                                            " runs past the chunk's ", chunk.size(), " bytes"));
  }
  Ros1Fields fields;
  const std::string_view header(reinterpret_cast<const char*>(chunk.data() + header_at), header_len);
  uint8_t op = 0;
  uint32_t conn = 0;
  if (!ParseRos1Header(header, &fields) || !Ros1Field(fields, "op", &op) || op != kRos1OpMessageData ||
      !Ros1Field(fields, "conn", &conn) || conn != connection) {
    return absl::DataLossError(absl::StrCat(where, ": no message data record of connection ", connection,
                                            " at chunk offset ", offset));
  }
  return chunk.subspan(header_at + header_len + 4, data_len);
}

}  // namespace uavtrack::rosbag
