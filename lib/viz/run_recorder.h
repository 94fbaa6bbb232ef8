// Records a run (scans, detections, tracks, ego poses) as an MCAP file that
// Foxglove Studio opens: protobuf messages of Foxglove's well-known schemas
// (scene_messages.h) on four channels, each message logged at its scan's
// time. The programs' --mcap flag (uavtrack_track, uavtrack_ground_station)
// is this class; it writes as it goes (mcap_writer.h), so a session of any
// length costs one chunk of memory.
#ifndef UAVTRACK_VIZ_RUN_RECORDER_H_
#define UAVTRACK_VIZ_RUN_RECORDER_H_

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <google/protobuf/message.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lib/core/perception_frame.h"
#include "lib/core/scan.h"
#include "lib/mcap/mcap_writer.h"

namespace uavtrack::viz {

inline constexpr char kPointsTopic[] = "/uavtrack/points";          // foxglove.PointCloud
inline constexpr char kDetectionsTopic[] = "/uavtrack/detections";  // foxglove.SceneUpdate
inline constexpr char kTracksTopic[] = "/uavtrack/tracks";          // foxglove.SceneUpdate
inline constexpr char kTransformTopic[] = "/tf";                    // foxglove.FrameTransform

class RunRecorder {
 public:
  // Creates `path`; errors name it.
  static absl::StatusOr<std::unique_ptr<RunRecorder>> Open(const std::string& path,
                                                          const mcap::WriterOptions& options = {});

  // The scan's points on kPointsTopic, in its sensor's frame. A channel is
  // made with its first message, so a run without scans has no points
  // channel.
  absl::Status WriteScan(const Scan& scan);
  // The frame's ego pose on kTransformTopic, its detections on
  // kDetectionsTopic, its tracks on kTracksTopic with the deletion of the
  // tracks of the previous frame that it no longer has. t_ns must be >= 0
  // (MCAP times are unsigned).
  absl::Status WriteFrame(const PerceptionFrame& frame);
  // Finishes the file (mcap::McapWriter::Close).
  absl::Status Close();

  const mcap::WriterCounts& counts() const { return writer_->counts(); }

 private:
  explicit RunRecorder(std::unique_ptr<mcap::McapWriter> writer) : writer_(std::move(writer)) {}
  absl::Status Write(const std::string& topic, int64_t t_ns, const google::protobuf::Message& message);

  std::unique_ptr<mcap::McapWriter> writer_;
  std::map<std::string, uint16_t> schema_ids_;   // by full message name
  std::map<std::string, uint16_t> channel_ids_;  // by topic
  std::set<int64_t> shown_tracks_;               // ids drawn by the last frame
};

}  // namespace uavtrack::viz

#endif  // UAVTRACK_VIZ_RUN_RECORDER_H_
