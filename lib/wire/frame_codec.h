// Track frames on the wire: what a session returns per scan (its
// detections and the tracks after it) as the service sends it.
#ifndef UAVTRACK_WIRE_FRAME_CODEC_H_
#define UAVTRACK_WIRE_FRAME_CODEC_H_

#include <vector>

#include "lib/core/detection.h"
#include "lib/core/perception_frame.h"
#include "lib/core/track_estimate.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::wire {

v1::TrackFrame EncodeFrame(const PerceptionFrame& frame);

// The tracks of a frame back as library types (covariance and model
// probabilities excepted: the wire carries the covariance only), for
// clients and for tests comparing the service with a direct run.
std::vector<TrackEstimate> DecodeTracks(const v1::TrackFrame& frame);

}  // namespace uavtrack::wire

#endif  // UAVTRACK_WIRE_FRAME_CODEC_H_
