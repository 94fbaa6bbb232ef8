#include "lib/livox/packet_file.h"

#include "absl/strings/str_cat.h"
#include "lib/livox/byte_order.h"

namespace uavtrack::livox {

absl::StatusOr<PacketFileWriter> PacketFileWriter::Open(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return absl::PermissionDeniedError(absl::StrCat("cannot write \"", path, "\""));
  return PacketFileWriter(path, f);
}

absl::Status PacketFileWriter::Write(absl::Span<const uint8_t> datagram) {
  if (file_ == nullptr) return absl::FailedPreconditionError("packet file closed");
  if (datagram.size() > kMaxDatagramBytes) return absl::InvalidArgumentError("datagram longer than 65,535 bytes");
  uint8_t prefix[4];
  StoreLe(prefix, datagram.size(), 4);
  if (std::fwrite(prefix, 1, 4, file_.get()) != 4 ||
      std::fwrite(datagram.data(), 1, datagram.size(), file_.get()) != datagram.size()) {
    return absl::DataLossError(absl::StrCat("writing \"", path_, "\" failed"));
  }
  return absl::OkStatus();
}

absl::Status PacketFileWriter::Close() {
  if (file_ == nullptr) return absl::OkStatus();
  const bool ok = std::fflush(file_.get()) == 0;
  file_.reset();
  return ok ? absl::OkStatus() : absl::DataLossError(absl::StrCat("writing \"", path_, "\" failed"));
}

absl::Status ReadPacketFile(const std::string& path,
                            const std::function<absl::Status(absl::Span<const uint8_t>)>& each) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (f == nullptr) return absl::NotFoundError(absl::StrCat("cannot read \"", path, "\""));
  std::vector<uint8_t> buffer;
  uint64_t offset = 0;
  while (true) {
    uint8_t prefix[4];
    const size_t got = std::fread(prefix, 1, 4, f.get());
    if (got == 0) return absl::OkStatus();
    if (got != 4) {
      return absl::DataLossError(absl::StrCat("\"", path, "\": record length cut short at byte ", offset));
    }
    const uint32_t n = LoadU32(prefix);
    if (n > kMaxDatagramBytes) {
      return absl::DataLossError(
          absl::StrCat("\"", path, "\": record of ", n, " bytes at byte ", offset, " (at most 65,535)"));
    }
    buffer.resize(n);
    if (std::fread(buffer.data(), 1, n, f.get()) != n) {
      return absl::DataLossError(absl::StrCat("\"", path, "\": record at byte ", offset, " cut short"));
    }
    offset += 4 + n;
    if (absl::Status s = each(buffer); !s.ok()) return s;
  }
}

absl::Status WritePacketFile(const std::string& path, const std::vector<std::vector<uint8_t>>& datagrams) {
  absl::StatusOr<PacketFileWriter> writer = PacketFileWriter::Open(path);
  if (!writer.ok()) return writer.status();
  for (const std::vector<uint8_t>& d : datagrams) {
    if (absl::Status s = writer->Write(d); !s.ok()) return s;
  }
  return writer->Close();
}

}  // namespace uavtrack::livox
