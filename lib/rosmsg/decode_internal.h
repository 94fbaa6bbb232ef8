// What the decoders of decode.h share: the walk over a whole message and the
// std_msgs/Header read. Internal to lib/rosmsg (decode.cc, decode_points.cc,
// decode_poses.cc); other code should call the decoders of decode.h.
#ifndef UAVTRACK_ROSMSG_DECODE_INTERNAL_H_
#define UAVTRACK_ROSMSG_DECODE_INTERNAL_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/rosmsg/message_reader.h"
#include "lib/rosmsg/message_schema.h"

namespace uavtrack::rosmsg::internal {

// The message walked in full, with the accessor on its root. Holds what the
// accessor points into, so it is neither copied nor moved.
struct WalkedMessage {
  MessageBytes bytes;
  MessageNode root;
};

// `raw` opened and walked into `out`: all of it, or only the root's first
// `max_root_fields` fields (WalkMessage).
absl::Status WalkWhole(const MessageSchema& schema, absl::Span<const uint8_t> raw, WalkedMessage* out,
                       size_t max_root_fields = std::numeric_limits<size_t>::max());

struct StampAndFrame {
  int64_t t_ns = 0;
  std::string frame_id;
};

// header.stamp and header.frame_id of `message`.
absl::StatusOr<StampAndFrame> ReadHeader(const MessageRef& message);

}  // namespace uavtrack::rosmsg::internal

#endif  // UAVTRACK_ROSMSG_DECODE_INTERNAL_H_
