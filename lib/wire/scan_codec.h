// Scans and poses on the wire (proto/uavtrack/v1/perception_service.proto)
// and back: points as packed little-endian float32, not one message per
// point. The server decodes what clients encode with the same two functions,
// so the byte layout is defined once.
#ifndef UAVTRACK_WIRE_SCAN_CODEC_H_
#define UAVTRACK_WIRE_SCAN_CODEC_H_

#include "absl/status/statusor.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::wire {

struct DecodedScan {
  Scan scan;
  Pose pose;  // validated, as sent: the detector normalises the quaternion
};

// InvalidArgument naming the field: no pose, `xyz` not a multiple of 12 bytes,
// `intensity` or `time_offset_ns` neither empty nor 4 bytes per point, a
// pose with a non-finite number or a quaternion off unit length by more than
// kQuaternionNormTolerance (core/pose.h). Points may be non-finite: the
// detector drops them and counts them.
absl::StatusOr<DecodedScan> DecodeScan(const v1::ScanMessage& message);

// The inverse: intensity is sent only when some point's is not +0.0,
// time offsets only when the scan has them.
v1::ScanMessage EncodeScan(const Scan& scan, const Pose& pose);

// A pose on the wire, as it is (not normalised).
void EncodePose(const Pose& pose, v1::Pose* out);

}  // namespace uavtrack::wire

#endif  // UAVTRACK_WIRE_SCAN_CODEC_H_
