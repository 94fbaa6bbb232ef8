// The record layout of a ROS 1 bag (format 2.0, ROS wiki "Bags/Format/2.0"),
// checked before librosbag reads the file: librosbag allocates whatever
// record length it reads and follows offsets without bounds checks, so a cut
// or corrupt bag would crash it. Every top-level record must fit in the file,
// the index must point at records of the kinds it names, and an index
// entry's offset must fall inside its chunk. Internal to lib/rosbag (the
// ROS 1 store, ros1_store.cc); other code opens bags through ros1_store.h.
#ifndef UAVTRACK_ROSBAG_ROS1_BAG_RECORDS_H_
#define UAVTRACK_ROSBAG_ROS1_BAG_RECORDS_H_

#include <cstdint>
#include <map>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::rosbag {

struct Ros1Chunk {
  bool uncompressed = false;
  std::string compression;    // "none", "bz2" or "lz4"
  uint64_t data_pos = 0;      // file offset of the chunk's (compressed) data
  uint32_t data_len = 0;      // its length in the file
  uint32_t size = 0;          // its uncompressed size
};

struct Ros1Layout {
  std::map<uint64_t, Ros1Chunk> chunks;  // by the chunk record's file offset
};

// Whether the file starts with the version line "#ROSBAG V2.0\n".
bool HasRos1VersionLine(const std::string& path);

// Opens the bag and walks its top-level records, checking each and then the
// index against them; the chunks found. NotFound, InvalidArgument and
// DataLoss as OpenRos1Store (ros1_store.h) says.
absl::StatusOr<Ros1Layout> ReadRos1Layout(const std::string& path);

// An index entry must point inside its chunk, room for a record's lengths.
absl::Status CheckRos1IndexEntry(const Ros1Layout& layout, uint64_t chunk_pos, uint32_t offset,
                                 const std::string& path);

// In an uncompressed chunk the message record is checked on the file before
// librosbag reads it; a compressed chunk's records are only in librosbag's
// buffer, out of reach (they are trusted).
absl::Status CheckRos1MessageRecord(const Ros1Layout& layout, int fd, uint64_t chunk_pos, uint32_t offset,
                                    const std::string& where);

// The data of the message data record at `offset` in a chunk's
// decompressed bytes, checked to be a message of `connection`: what
// librosbag would copy out of its own buffer. DataLoss naming `where`.
absl::StatusOr<absl::Span<const uint8_t>> Ros1MessageDataInChunk(absl::Span<const uint8_t> chunk, uint32_t offset,
                                                                 uint32_t connection, const std::string& where);

}  // namespace uavtrack::rosbag

#endif  // UAVTRACK_ROSBAG_ROS1_BAG_RECORDS_H_
