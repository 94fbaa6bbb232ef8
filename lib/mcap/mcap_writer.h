// Writes MCAP files (https://mcap.dev/spec, format version 0) as they go:
// messages are grouped into chunks, each chunk followed by its message
// index records, and Close() writes the Data End record, the summary
// (schemas, channels, statistics, chunk indexes), the summary offsets, the
// footer and the closing magic. Only the open chunk is held in memory, so a
// long session costs a chunk's worth of memory; a process that dies leaves a
// file that a streaming reader reads up to its last whole chunk (the spec's
// summary is optional: "readers ... must tolerate its absence").
// Used by lib/viz to record runs for Foxglove Studio; read back by
// mcap_reader.h.
#ifndef UAVTRACK_MCAP_MCAP_WRITER_H_
#define UAVTRACK_MCAP_MCAP_WRITER_H_

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace uavtrack::mcap {

enum class ChunkCompression {
  kNone,  // compression "" in the Chunk record
  kZstd,  // compression "zstd" (the spec's well-known compressions)
};

struct WriterOptions {
  std::string profile;  // the Header's profile; "" for none (spec: Header)
  std::string library = "uavtrack";
  // A chunk is closed once its uncompressed records reach this many bytes
  // (one message larger than this is a chunk by itself).
  uint64_t chunk_size = 1 << 20;
  // Also closed once its messages span this much log time (0: no limit):
  // a slow stream (a ground station's tracks) then reaches the disk at
  // least this often, which bounds what a crash loses.
  uint64_t chunk_span_ns = 0;
  ChunkCompression compression = ChunkCompression::kNone;
};

// What has been written so far, for reports and tests.
struct WriterCounts {
  uint64_t messages = 0;
  uint32_t chunks = 0;
  uint64_t bytes = 0;  // written to the file
};

class McapWriter {
 public:
  // Creates (truncates) `path` and writes the magic and the Header.
  static absl::StatusOr<std::unique_ptr<McapWriter>> Open(const std::string& path,
                                                         const WriterOptions& options = {});
  // Closes the file if Close() was not called (its error is then lost).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // A Schema record (written at once, outside chunks, and again in the
  // summary); returns its id, from 1 (0 means "no schema" in the spec).
  absl::StatusOr<uint16_t> AddSchema(absl::string_view name, absl::string_view encoding,
                                     absl::string_view data);
  // A Channel record over a schema AddSchema returned (or 0: none); ids
  // from 1. InvalidArgument for an unknown schema id.
  absl::StatusOr<uint16_t> AddChannel(uint16_t schema_id, absl::string_view topic,
                                      absl::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata = {});
  // A Message record in the open chunk; its sequence number counts the
  // channel's messages from 0. Log times may come in any order (a chunk
  // keeps its minimum and maximum). InvalidArgument for an unknown channel.
  absl::Status WriteMessage(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                            absl::string_view data);
  // Writes the open chunk, the summary and the footer, and closes the file.
  // Writing after Close() is FailedPrecondition; a second Close() is OK.
  absl::Status Close();

  const std::string& path() const { return path_; }
  const WriterCounts& counts() const { return counts_; }

 private:
  struct ChunkInProgress;
  struct Summary;
  McapWriter(const std::string& path, std::FILE* file, const WriterOptions& options);

  absl::Status Append(absl::string_view bytes);  // to the file, into the data CRC
  absl::Status WriteChunk();
  absl::Status WriteSummaryAndFooter();
  absl::Status FileError(absl::string_view what) const;

  const std::string path_;
  std::FILE* file_;
  const WriterOptions options_;
  bool closed_ = false;
  uint32_t data_crc_ = 0;  // over every byte up to Data End (spec: Data End)
  WriterCounts counts_;
  std::unique_ptr<ChunkInProgress> chunk_;
  std::unique_ptr<Summary> summary_;
};

}  // namespace uavtrack::mcap

#endif  // UAVTRACK_MCAP_MCAP_WRITER_H_
