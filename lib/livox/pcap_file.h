// UDP datagrams out of a packet capture: what tcpdump or Wireshark record
// of a Mid-360's stream (`tcpdump -i eth0 -w mid360.pcap udp`). libpcap
// reads the file, classic pcap (either byte order, microsecond or
// nanosecond stamps) or pcapng; this code takes apart the link layer and
// IPv4 to hand on each UDP payload, so that the bridge's --replay_packets
// feeds a capture through the same decoder and frame assembler as live
// packets (docs/formats.md, "Packet captures").
//
// Link layers: Ethernet (with 802.1Q/802.1ad VLAN tags; also what Linux's
// loopback records), Linux cooked capture v1 and v2 (`tcpdump -i any`),
// BSD loopback (NULL, LOOP) and raw IPv4. IPv6 and non-UDP packets are
// skipped; so are IP fragments (a Mid-360 datagram fits one Ethernet frame)
// and packets cut by the capture's snapshot length, which are counted.
#ifndef UAVTRACK_LIVOX_PCAP_FILE_H_
#define UAVTRACK_LIVOX_PCAP_FILE_H_

#include <cstdint>
#include <functional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::livox {

// Whether the file starts with a pcap or pcapng magic number (its content,
// not its name, says what it is).
bool IsPacketCapture(const std::string& path);

struct CaptureCounts {
  int64_t packets = 0;         // records in the file
  int64_t udp_datagrams = 0;   // handed to `each`
  int64_t skipped = 0;         // not IPv4 UDP (ARP, TCP, IPv6, ...)
  int64_t fragments = 0;       // IPv4 fragments, not reassembled
  int64_t truncated = 0;       // cut by the snapshot length
};

// "packets: 18 captured, 18 UDP datagrams; skipped: 0 other, 0 IP
// fragments, 0 cut by the snapshot length".
std::string FormatCaptureCounts(const CaptureCounts& counts);

// Calls `each` with the payload of every IPv4 UDP datagram, in file order;
// stops early with the status `each` returns. NotFound for a file that
// cannot be opened; InvalidArgument for one that is no capture or has a
// link type not listed above; DataLoss naming the record for a file cut
// short or corrupt (the datagrams before it are delivered first).
absl::StatusOr<CaptureCounts> ReadCaptureUdpPayloads(
    const std::string& path, const std::function<absl::Status(absl::Span<const uint8_t>)>& each);

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_PCAP_FILE_H_
