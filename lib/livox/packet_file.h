// A recorded stream of raw datagrams, as the sensor sent them: the bridge's
// --record_packets writes one, --replay_packets reads it back through the
// same decoder and assembler as live packets.
//
// Format: a sequence of records, each a little-endian u32 byte count n
// (0 <= n <= 65,535, the largest UDP payload) followed by the n bytes of one
// datagram. No file header, no padding, nothing else. A file ending inside
// a record is DataLoss (the records before it are delivered first).
#ifndef UAVTRACK_LIVOX_PACKET_FILE_H_
#define UAVTRACK_LIVOX_PACKET_FILE_H_

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::livox {

inline constexpr uint32_t kMaxDatagramBytes = 65535;

class PacketFileWriter {
 public:
  static absl::StatusOr<PacketFileWriter> Open(const std::string& path);
  absl::Status Write(absl::Span<const uint8_t> datagram);
  absl::Status Close();  // also on destruction, ignoring errors

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  PacketFileWriter(std::string path, std::FILE* file) : path_(std::move(path)), file_(file) {}
  std::string path_;
  std::unique_ptr<std::FILE, Closer> file_;
};

// Calls `each` with every datagram of the file, in order; stops early (and
// returns that status) when `each` returns an error. NotFound for a file
// that cannot be opened; DataLoss for a record longer than 65,535 bytes or
// cut short, naming the byte offset.
absl::Status ReadPacketFile(const std::string& path,
                            const std::function<absl::Status(absl::Span<const uint8_t>)>& each);

absl::Status WritePacketFile(const std::string& path, const std::vector<std::vector<uint8_t>>& datagrams);

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_PACKET_FILE_H_
