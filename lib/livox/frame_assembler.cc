#include "lib/livox/frame_assembler.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"

namespace uavtrack::livox {

int64_t AssemblerCounters::dropped() const {
  int64_t n = duplicates + out_of_order + time_jumps + bad_crc;
  for (int k = 1; k < kNumPacketFaults; ++k) n += faults[k];
  return n;
}

std::string FormatCounters(const AssemblerCounters& c) {
  std::string faults;
  for (int k = 1; k < kNumPacketFaults; ++k) {
    absl::StrAppend(&faults, k > 1 ? " " : "", PacketFaultName(static_cast<PacketFault>(k)), " ", c.faults[k]);
  }
  return absl::StrCat("datagrams ", c.datagrams, " packets_ok ", c.packets_ok, " imu_skipped ", c.imu_packets,
                      " dropped ", c.dropped(), " (", faults, " bad_crc ", c.bad_crc, " duplicate ", c.duplicates,
                      " out_of_order ", c.out_of_order, " time_jump ", c.time_jumps, ") resyncs ", c.resyncs,
                      " bad_crc_kept ", c.bad_crc_kept, " points ", c.points, " zero_points ", c.zero_points,
                      " far_points ", c.far_points, " non_finite_points ", c.non_finite_points, " overflow_points ",
                      c.overflow_points, " frames ", c.frames);
}

absl::StatusOr<FrameAssembler> FrameAssembler::Create(AssemblerOptions options) {
  if (options.frame_ns < 1'000'000 || options.frame_ns > 1'000'000'000) {
    return absl::InvalidArgumentError(
        absl::StrCat("frame length ", options.frame_ns, " ns: must be between 1 ms and 1 s"));
  }
  if (options.max_jump_ns < options.frame_ns) {
    return absl::InvalidArgumentError("max_jump_ns must be at least the frame length");
  }
  if (options.resync_packets < 1) return absl::InvalidArgumentError("resync_packets must be at least 1");
  if (options.max_points_per_frame < 1) return absl::InvalidArgumentError("max_points_per_frame must be at least 1");
  if (!(options.max_range_m > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("max_range_m ", options.max_range_m, ": must be above 0"));
  }
  return FrameAssembler(std::move(options));
}

uint64_t FrameAssembler::WindowStart(uint64_t t_ns) const {
  return t_ns - t_ns % static_cast<uint64_t>(options_.frame_ns);
}

void FrameAssembler::AddDatagram(absl::Span<const uint8_t> datagram, std::vector<Scan>* out) {
  PacketFault fault = PacketFault::kNone;
  absl::StatusOr<DecodedPacket> packet = DecodePacket(datagram, &fault);
  ++counters_.datagrams;
  if (!packet.ok()) {
    ++counters_.faults[static_cast<int>(fault)];
    return;
  }
  Take(*packet, out);
}

void FrameAssembler::AddPacket(const DecodedPacket& packet, std::vector<Scan>* out) {
  ++counters_.datagrams;
  Take(packet, out);
}

void FrameAssembler::Flush(std::vector<Scan>* out) {
  if (!frame_.has_value()) return;
  counters_.points += static_cast<int64_t>(frame_->points.size());
  ++counters_.frames;
  out->push_back(*std::move(frame_));
  frame_.reset();
}

void FrameAssembler::Take(const DecodedPacket& packet, std::vector<Scan>* out) {
  if (packet.header.data_type == static_cast<uint8_t>(DataType::kImu)) {
    // IMU packets share the header (docs/livox-mid360.md §3.4) but carry no
    // points; the detector has no use for them.
    ++counters_.imu_packets;
    return;
  }
  if (!packet.crc_ok) {
    if (!options_.keep_bad_crc) {
      ++counters_.bad_crc;
      return;
    }
    ++counters_.bad_crc_kept;
  }
  // Unsigned throughout, as on the wire: no overflow on wild timestamps.
  const uint64_t t = packet.header.timestamp_ns;
  if (!InTimeOrder(t, out)) return;
  ++counters_.packets_ok;

  const uint64_t window = WindowStart(t);
  if (frame_.has_value() && frame_window_ != window) Flush(out);
  if (!frame_.has_value()) {
    frame_.emplace();
    frame_window_ = window;
    // DecodePacket refuses timestamps past kMaxTimestampNs: the window fits.
    frame_->t_ns = static_cast<int64_t>(window);
    frame_->sensor_id = options_.sensor_id;
  }
  AddPoints(packet, window);
}

bool FrameAssembler::InTimeOrder(uint64_t t, std::vector<Scan>* out) {
  if (last_ns_.has_value()) {
    const uint64_t forward = t - *last_ns_;
    const uint64_t backward = *last_ns_ - t;
    const uint64_t max_jump = static_cast<uint64_t>(options_.max_jump_ns);
    const bool later = t > *last_ns_;
    const bool jumped = later ? forward > max_jump : backward > max_jump;
    if (jumped) {
      const bool continues_run = jump_last_ns_.has_value() && t > *jump_last_ns_ && t - *jump_last_ns_ <= max_jump;
      jump_run_ = continues_run ? jump_run_ + 1 : 1;
      jump_last_ns_ = t;
      if (jump_run_ < options_.resync_packets) {
        ++counters_.time_jumps;
        return false;
      }
      // Enough packets agree on the new time line: follow it. The packets of
      // the run before this one stay counted as time jumps.
      ++counters_.resyncs;
      Flush(out);
      last_ns_.reset();
    } else if (t == *last_ns_) {
      ++counters_.duplicates;
      return false;
    } else if (t < *last_ns_) {
      ++counters_.out_of_order;
      return false;
    }
  }
  jump_run_ = 0;
  jump_last_ns_.reset();
  last_ns_ = t;
  return true;
}

void FrameAssembler::AddPoints(const DecodedPacket& packet, uint64_t window) {
  const double max_range = options_.max_range_m;
  for (int i = 0; i < static_cast<int>(packet.points.size()); ++i) {
    const PacketPoint& q = packet.points[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
      ++counters_.non_finite_points;
      continue;
    }
    if (q.x == 0.0f && q.y == 0.0f && q.z == 0.0f) {
      ++counters_.zero_points;
      continue;
    }
    // Squared in double: a coordinate of 2e6 m squared does not lose the comparison.
    const double range2 = double{q.x} * q.x + double{q.y} * q.y + double{q.z} * q.z;
    if (range2 > max_range * max_range) {
      ++counters_.far_points;
      continue;
    }
    if (static_cast<int64_t>(frame_->points.size()) >= options_.max_points_per_frame) {
      ++counters_.overflow_points;
      continue;
    }
    frame_->points.push_back(LidarPoint{q.x, q.y, q.z, static_cast<float>(q.reflectivity)});
    // Below frame_ns (<= 1 s) plus one packet span (6.5 ms at most): fits u32.
    frame_->time_offset_ns.push_back(static_cast<uint32_t>(PointTimeNs(packet.header, i) - window));
  }
}

}  // namespace uavtrack::livox
