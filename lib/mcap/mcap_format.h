// The MCAP container's constants, from the MCAP specification
// (https://mcap.dev/spec, format version 0): the magic at both ends of a
// file and the opcode of each record. A record is its opcode (uint8), its
// content length (uint64, little-endian) and the content; every integer in
// MCAP is little-endian, a string is a uint32 byte length and the bytes.
// Read by mcap_reader.h, written by mcap_writer.h.
#ifndef UAVTRACK_MCAP_MCAP_FORMAT_H_
#define UAVTRACK_MCAP_MCAP_FORMAT_H_

#include <cstddef>
#include <cstdint>

namespace uavtrack::mcap {

// "\x89MCAP0\r\n": the last character before \r\n is the major version.
inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr size_t kMagicSize = sizeof(kMagic);
// opcode (1) + content length (8).
inline constexpr size_t kRecordPrefixSize = 9;

enum class Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

}  // namespace uavtrack::mcap

#endif  // UAVTRACK_MCAP_MCAP_FORMAT_H_
