#include "lib/mavlink/messages.h"

#include <type_traits>
#include <utility>

#include "absl/strings/str_format.h"

namespace uavtrack::mavlink {
namespace {

constexpr size_t kCallsignSize = 9;  // char[9]

// Little-endian fields appended in wire order.
class PayloadWriter {
 public:
  explicit PayloadWriter(size_t size) { bytes_.reserve(size); }
  template <typename T>
  void Put(T value) {
    const auto bits = static_cast<std::make_unsigned_t<T>>(value);
    for (size_t i = 0; i < sizeof(T); ++i) bytes_.push_back(static_cast<uint8_t>(bits >> (8 * i)));
  }
  void PutChars(const std::string& text, size_t size) {
    for (size_t i = 0; i < size; ++i) bytes_.push_back(i < text.size() ? static_cast<uint8_t>(text[i]) : 0);
  }
  std::vector<uint8_t> Take() { return std::move(bytes_); }

 private:
  std::vector<uint8_t> bytes_;
};

// Reads fields in wire order from a payload filled back with zeros to the
// message's size.
class PayloadReader {
 public:
  PayloadReader(absl::Span<const uint8_t> payload, size_t size) : bytes_(payload.begin(), payload.end()) {
    bytes_.resize(size, 0);
  }
  template <typename T>
  T Get() {
    std::make_unsigned_t<T> bits = 0;
    for (size_t i = 0; i < sizeof(T); ++i) bits |= static_cast<std::make_unsigned_t<T>>(bytes_[at_ + i]) << (8 * i);
    at_ += sizeof(T);
    return static_cast<T>(bits);
  }
  std::string GetChars(size_t size) {
    std::string text(bytes_.begin() + at_, bytes_.begin() + at_ + size);
    at_ += size;
    return text.substr(0, text.find('\0'));
  }

 private:
  std::vector<uint8_t> bytes_;
  size_t at_ = 0;
};

absl::Status CheckLength(absl::Span<const uint8_t> payload, size_t size, const char* name) {
  if (payload.size() <= size) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("%s payload of %d bytes, longer than its %d", name, payload.size(), size));
}

}  // namespace

std::vector<uint8_t> PackHeartbeat(const Heartbeat& message) {
  PayloadWriter out(kHeartbeatSize);
  out.Put<uint32_t>(message.custom_mode);
  out.Put<uint8_t>(message.type);
  out.Put<uint8_t>(message.autopilot);
  out.Put<uint8_t>(message.base_mode);
  out.Put<uint8_t>(message.system_status);
  out.Put<uint8_t>(message.mavlink_version);
  return out.Take();
}

std::vector<uint8_t> PackAdsbVehicle(const AdsbVehicle& message) {
  PayloadWriter out(kAdsbVehicleSize);
  out.Put<uint32_t>(message.icao_address);
  out.Put<int32_t>(message.lat_degE7);
  out.Put<int32_t>(message.lon_degE7);
  out.Put<int32_t>(message.altitude_mm);
  out.Put<uint16_t>(message.heading_cdeg);
  out.Put<uint16_t>(message.hor_velocity_cms);
  out.Put<int16_t>(message.ver_velocity_cms);
  out.Put<uint16_t>(message.flags);
  out.Put<uint16_t>(message.squawk);
  out.Put<uint8_t>(message.altitude_type);
  out.PutChars(message.callsign.substr(0, kCallsignSize - 1), kCallsignSize);
  out.Put<uint8_t>(message.emitter_type);
  out.Put<uint8_t>(message.tslc_s);
  return out.Take();
}

absl::StatusOr<Heartbeat> UnpackHeartbeat(absl::Span<const uint8_t> payload) {
  if (absl::Status length = CheckLength(payload, kHeartbeatSize, "HEARTBEAT"); !length.ok()) return length;
  PayloadReader in(payload, kHeartbeatSize);
  Heartbeat message;
  message.custom_mode = in.Get<uint32_t>();
  message.type = in.Get<uint8_t>();
  message.autopilot = in.Get<uint8_t>();
  message.base_mode = in.Get<uint8_t>();
  message.system_status = in.Get<uint8_t>();
  message.mavlink_version = in.Get<uint8_t>();
  return message;
}

absl::StatusOr<AdsbVehicle> UnpackAdsbVehicle(absl::Span<const uint8_t> payload) {
  if (absl::Status length = CheckLength(payload, kAdsbVehicleSize, "ADSB_VEHICLE"); !length.ok()) return length;
  PayloadReader in(payload, kAdsbVehicleSize);
  AdsbVehicle message;
  message.icao_address = in.Get<uint32_t>();
  message.lat_degE7 = in.Get<int32_t>();
  message.lon_degE7 = in.Get<int32_t>();
  message.altitude_mm = in.Get<int32_t>();
  message.heading_cdeg = in.Get<uint16_t>();
  message.hor_velocity_cms = in.Get<uint16_t>();
  message.ver_velocity_cms = in.Get<int16_t>();
  message.flags = in.Get<uint16_t>();
  message.squawk = in.Get<uint16_t>();
  message.altitude_type = in.Get<uint8_t>();
  message.callsign = in.GetChars(kCallsignSize);
  message.emitter_type = in.Get<uint8_t>();
  message.tslc_s = in.Get<uint8_t>();
  return message;
}

std::optional<uint8_t> CrcExtraOf(uint32_t message_id) {
  switch (message_id) {
    case kHeartbeatId:
      return kHeartbeatCrcExtra;
    case kAdsbVehicleId:
      return kAdsbVehicleCrcExtra;
    default:
      return std::nullopt;
  }
}

}  // namespace uavtrack::mavlink
