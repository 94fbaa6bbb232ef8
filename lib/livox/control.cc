#include "lib/livox/control.h"

#include <arpa/inet.h>

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/core/crc32.h"
#include "lib/livox/byte_order.h"
#include "lib/livox/crc.h"

namespace uavtrack::livox {
namespace {

// Header offsets, docs/livox-mid360.md §6.1.
constexpr size_t kCmdOffSof = 0;
constexpr size_t kCmdOffVersion = 1;
constexpr size_t kCmdOffLength = 2;
constexpr size_t kCmdOffSeq = 4;
constexpr size_t kCmdOffCmdId = 8;
constexpr size_t kCmdOffCmdType = 10;
constexpr size_t kCmdOffSenderType = 11;
constexpr size_t kCmdOffCrc16 = 18;
constexpr size_t kCmdOffCrc32 = 20;

const char* ReturnCodeName(uint8_t code) {
  switch (code) {
    case 0x00: return "success";
    case 0x01: return "failure";
    case 0x02: return "not permitted now";
    case 0x03: return "out of range";
    case 0x20: return "parameter not supported";
    case 0x21: return "needs reboot";
    case 0x22: return "read-only";
    case 0x23: return "bad length";
    case 0x24: return "key_num mismatch";
    default: return "unknown return code";
  }
}

}  // namespace

std::vector<uint8_t> EncodeControlFrame(const ControlFrame& frame) {
  std::vector<uint8_t> out(kControlHeaderSize + frame.data.size(), 0);
  out[kCmdOffSof] = kControlSof;
  out[kCmdOffVersion] = 0;
  StoreLe(&out[kCmdOffLength], kControlHeaderSize + frame.data.size(), 2);
  StoreLe(&out[kCmdOffSeq], frame.seq_num, 4);
  StoreLe(&out[kCmdOffCmdId], frame.cmd_id, 2);
  out[kCmdOffCmdType] = frame.cmd_type;
  out[kCmdOffSenderType] = frame.sender_type;
  StoreLe(&out[kCmdOffCrc16], Crc16CcittFalse(absl::MakeConstSpan(out).subspan(0, kCmdOffCrc16)), 2);
  // docs/livox-mid360.md §6.1: crc32 is 0 when the data length is 0.
  StoreLe(&out[kCmdOffCrc32], frame.data.empty() ? 0 : Crc32(frame.data), 4);
  std::copy(frame.data.begin(), frame.data.end(), out.begin() + kControlHeaderSize);
  return out;
}

absl::StatusOr<ControlFrame> DecodeControlFrame(absl::Span<const uint8_t> d) {
  if (d.size() < kControlHeaderSize) {
    return absl::InvalidArgumentError(absl::StrCat("control frame: ", d.size(), " bytes, the header is 24"));
  }
  if (d[kCmdOffSof] != kControlSof) return absl::InvalidArgumentError("control frame: sof is not 0xAA");
  if (d[kCmdOffVersion] != 0) return absl::InvalidArgumentError("control frame: version is not 0");
  const uint16_t length = LoadU16(&d[kCmdOffLength]);
  if (length != d.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("control frame: length field ", length, " but ", d.size(), " bytes"));
  }
  if (LoadU16(&d[kCmdOffCrc16]) != Crc16CcittFalse(d.subspan(0, kCmdOffCrc16))) {
    return absl::InvalidArgumentError("control frame: header CRC-16 mismatch");
  }
  const absl::Span<const uint8_t> data = d.subspan(kControlHeaderSize);
  if (LoadU32(&d[kCmdOffCrc32]) != (data.empty() ? 0 : Crc32(data))) {
    return absl::InvalidArgumentError("control frame: data CRC-32 mismatch");
  }
  ControlFrame frame;
  frame.seq_num = LoadU32(&d[kCmdOffSeq]);
  frame.cmd_id = LoadU16(&d[kCmdOffCmdId]);
  frame.cmd_type = d[kCmdOffCmdType];
  frame.sender_type = d[kCmdOffSenderType];
  frame.data.assign(data.begin(), data.end());
  return frame;
}

std::vector<uint8_t> EncodeDestinationCommand(const DestinationCommand& command) {
  ControlFrame frame;
  frame.cmd_id = kCmdSetParameters;
  frame.cmd_type = 0;
  frame.sender_type = 0;
  frame.seq_num = command.seq_num;
  std::vector<uint8_t>& d = frame.data;
  AppendLe(d, 2, 2);  // key_num
  AppendLe(d, 0, 2);  // rsvd
  AppendLe(d, kKeyPointCloudHostIpCfg, 2);
  AppendLe(d, 8, 2);
  d.insert(d.end(), command.host_ip.begin(), command.host_ip.end());
  AppendLe(d, command.host_port, 2);
  AppendLe(d, command.sensor_port, 2);
  AppendLe(d, kKeyWorkTargetMode, 2);
  AppendLe(d, 1, 2);
  d.push_back(command.work_mode);
  return EncodeControlFrame(frame);
}

absl::Status CheckSetParametersAck(absl::Span<const uint8_t> datagram, uint32_t seq_num) {
  absl::StatusOr<ControlFrame> frame = DecodeControlFrame(datagram);
  if (!frame.ok()) return frame.status();
  if (frame->cmd_id != kCmdSetParameters || frame->cmd_type != 1) {
    return absl::InvalidArgumentError(absl::StrFormat("control frame: cmd 0x%04x type %d is not the ACK of 0x0100",
                                                      frame->cmd_id, frame->cmd_type));
  }
  // SDK2 fills only 16 bits of seq_num (docs/livox-mid360.md §6.1): compare those.
  if ((frame->seq_num & 0xFFFF) != (seq_num & 0xFFFF)) {
    return absl::InvalidArgumentError(
        absl::StrCat("control frame: ACK of seq ", frame->seq_num, ", expected ", seq_num));
  }
  if (frame->data.size() < 3) return absl::InvalidArgumentError("control frame: ACK data shorter than 3 bytes");
  const uint8_t ret = frame->data[0];
  if (ret == 0) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrFormat("sensor refused the parameters: 0x%02x %s (key 0x%04x)", ret,
                                                       ReturnCodeName(ret), LoadU16(&frame->data[1])));
}

absl::StatusOr<std::array<uint8_t, 4>> ParseIpv4(const std::string& text) {
  in_addr addr{};
  if (inet_pton(AF_INET, text.c_str(), &addr) != 1) {
    return absl::InvalidArgumentError(absl::StrCat("not an IPv4 address: \"", text, "\""));
  }
  std::array<uint8_t, 4> ip;
  std::memcpy(ip.data(), &addr.s_addr, 4);  // network order: dotted order, byte 0 first
  return ip;
}

}  // namespace uavtrack::livox
