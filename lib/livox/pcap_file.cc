#include "lib/livox/pcap_file.h"

#include <pcap/pcap.h>

#include <cstdio>
#include <memory>
#include <optional>

#include "absl/strings/str_cat.h"

namespace uavtrack::livox {
namespace {

// Magic numbers: classic pcap (microsecond and nanosecond stamps, as
// written on either byte order) and pcapng's Section Header Block type.
constexpr uint32_t kPcapMagics[] = {0xa1b2c3d4, 0xd4c3b2a1, 0xa1b23c4d, 0x4d3cb2a1};
constexpr uint32_t kPcapngMagic = 0x0a0d0d0a;

constexpr uint16_t kEtherTypeIpv4 = 0x0800;
constexpr uint16_t kEtherTypeVlan = 0x8100;
constexpr uint16_t kEtherTypeQinQ = 0x88a8;
constexpr uint8_t kIpProtocolUdp = 17;

uint16_t Be16(const uint8_t* p) { return static_cast<uint16_t>(p[0] << 8 | p[1]); }

struct PcapCloser {
  void operator()(pcap_t* p) const { pcap_close(p); }
};

// Where the IPv4 header starts in a frame of link type `link`, or nullopt
// when the frame carries something else (or is too short to tell).
std::optional<size_t> Ipv4Offset(int link, const uint8_t* frame, size_t size) {
  switch (link) {
    case DLT_EN10MB: {
      size_t type_at = 12;
      auto tagged = [&] {
        const uint16_t type = Be16(frame + type_at);
        return type == kEtherTypeVlan || type == kEtherTypeQinQ;
      };
      while (size >= type_at + 2 && tagged()) type_at += 4;  // an 802.1Q / 802.1ad tag before the EtherType
      if (size < type_at + 2 || Be16(frame + type_at) != kEtherTypeIpv4) return std::nullopt;
      return type_at + 2;
    }
    case DLT_LINUX_SLL:  // 16-byte header, protocol in its last two bytes
      if (size < 16 || Be16(frame + 14) != kEtherTypeIpv4) return std::nullopt;
      return 16;
    case DLT_LINUX_SLL2:  // 20-byte header, protocol first
      if (size < 20 || Be16(frame) != kEtherTypeIpv4) return std::nullopt;
      return 20;
    case DLT_NULL:
    case DLT_LOOP: {  // a 4-byte address family, 2 for IPv4, in either byte order
      if (size < 4) return std::nullopt;
      const bool inet = (frame[0] == 2 && frame[1] == 0 && frame[2] == 0 && frame[3] == 0) ||
                        (frame[0] == 0 && frame[1] == 0 && frame[2] == 0 && frame[3] == 2);
      if (!inet) return std::nullopt;
      return 4;
    }
    case DLT_RAW:
    case DLT_IPV4:
      if (size < 1 || frame[0] >> 4 != 4) return std::nullopt;
      return 0;
    default:
      return std::nullopt;
  }
}

bool KnownLinkType(int link) {
  for (int known : {DLT_EN10MB, DLT_LINUX_SLL, DLT_LINUX_SLL2, DLT_NULL, DLT_LOOP, DLT_RAW, DLT_IPV4}) {
    if (link == known) return true;
  }
  return false;
}

enum class Packet { kUdp, kSkipped, kFragment, kTruncated };

// The UDP payload of one captured frame, in `payload` when kUdp.
Packet UdpPayload(int link, const pcap_pkthdr& header, const uint8_t* frame, absl::Span<const uint8_t>* payload) {
  const size_t size = header.caplen;
  const std::optional<size_t> ip = Ipv4Offset(link, frame, size);
  if (!ip) return Packet::kSkipped;
  if (size < *ip + 20) return header.caplen < header.len ? Packet::kTruncated : Packet::kSkipped;
  const uint8_t* h = frame + *ip;
  const size_t ihl = static_cast<size_t>(h[0] & 0x0f) * 4;
  if (h[0] >> 4 != 4 || ihl < 20 || h[9] != kIpProtocolUdp) return Packet::kSkipped;
  if ((Be16(h + 6) & 0x3fff) != 0) return Packet::kFragment;  // more-fragments flag or an offset
  const size_t udp_length = size < *ip + ihl + 8 ? 0 : Be16(h + ihl + 4);
  if (udp_length < 8) return header.caplen < header.len ? Packet::kTruncated : Packet::kSkipped;
  if (size < *ip + ihl + udp_length) return header.caplen < header.len ? Packet::kTruncated : Packet::kSkipped;
  *payload = absl::MakeConstSpan(h + ihl + 8, udp_length - 8);
  return Packet::kUdp;
}

}  // namespace

std::string FormatCaptureCounts(const CaptureCounts& c) {
  return absl::StrCat("packets: ", c.packets, " captured, ", c.udp_datagrams, " UDP datagrams; skipped: ", c.skipped,
                      " other, ", c.fragments, " IP fragments, ", c.truncated, " cut by the snapshot length");
}

bool IsPacketCapture(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  uint8_t b[4] = {0, 0, 0, 0};
  const size_t got = std::fread(b, 1, 4, f);
  std::fclose(f);
  if (got != 4) return false;
  const uint32_t le = uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 | uint32_t{b[3]} << 24;
  if (le == kPcapngMagic) return true;
  for (uint32_t magic : kPcapMagics) {
    if (le == magic) return true;
  }
  return false;
}

absl::StatusOr<CaptureCounts> ReadCaptureUdpPayloads(
    const std::string& path, const std::function<absl::Status(absl::Span<const uint8_t>)>& each) {
  if (std::FILE* f = std::fopen(path.c_str(), "rb"); f != nullptr) {
    std::fclose(f);
  } else {
    return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  }
  char error[PCAP_ERRBUF_SIZE] = "";
  std::unique_ptr<pcap_t, PcapCloser> capture(pcap_open_offline(path.c_str(), error));
  if (capture == nullptr) return absl::InvalidArgumentError(absl::StrCat(path, ": not a packet capture: ", error));
  const int link = pcap_datalink(capture.get());
  if (!KnownLinkType(link)) {
    const char* name = pcap_datalink_val_to_name(link);
    return absl::InvalidArgumentError(absl::StrCat(path, ": link type ", name ? name : "?", " (", link,
                                                   ") is not Ethernet, Linux cooked, loopback or raw IPv4"));
  }
  CaptureCounts counts;
  pcap_pkthdr* header = nullptr;
  const u_char* frame = nullptr;
  int got = 0;
  while ((got = pcap_next_ex(capture.get(), &header, &frame)) == 1) {
    ++counts.packets;
    absl::Span<const uint8_t> payload;
    switch (UdpPayload(link, *header, frame, &payload)) {
      case Packet::kUdp:
        ++counts.udp_datagrams;
        if (absl::Status s = each(payload); !s.ok()) return s;
        break;
      case Packet::kSkipped: ++counts.skipped; break;
      case Packet::kFragment: ++counts.fragments; break;
      case Packet::kTruncated: ++counts.truncated; break;
    }
  }
  if (got != PCAP_ERROR_BREAK) {
    return absl::DataLossError(absl::StrCat(path, ": record ", counts.packets + 1, ": ", pcap_geterr(capture.get())));
  }
  return counts;
}

}  // namespace uavtrack::livox
