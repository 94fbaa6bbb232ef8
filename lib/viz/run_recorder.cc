#include "lib/viz/run_recorder.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/viz/descriptor_set.h"
#include "lib/viz/scene_messages.h"

namespace uavtrack::viz {

absl::StatusOr<std::unique_ptr<RunRecorder>> RunRecorder::Open(const std::string& path,
                                                              const mcap::WriterOptions& options) {
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<mcap::McapWriter> writer, mcap::McapWriter::Open(path, options));
  return std::unique_ptr<RunRecorder>(new RunRecorder(std::move(writer)));
}

// Schemas and channels are made on first use; "protobuf" is both the schema
// and the message encoding (MCAP well-known encodings appendix).
absl::Status RunRecorder::Write(const std::string& topic, int64_t t_ns, const google::protobuf::Message& message) {
  if (t_ns < 0) {
    return absl::InvalidArgumentError(absl::StrCat(writer_->path(), ": ", topic, ": negative time ", t_ns));
  }
  auto channel = channel_ids_.find(topic);
  if (channel == channel_ids_.end()) {
    const google::protobuf::Descriptor& descriptor = *message.GetDescriptor();
    auto schema = schema_ids_.find(descriptor.full_name());
    if (schema == schema_ids_.end()) {
      UAVTRACK_ASSIGN_OR_RETURN(const uint16_t id,
                                writer_->AddSchema(descriptor.full_name(), "protobuf",
                                                   SerializedFileDescriptorSet(descriptor)));
      schema = schema_ids_.emplace(descriptor.full_name(), id).first;
    }
    UAVTRACK_ASSIGN_OR_RETURN(const uint16_t id, writer_->AddChannel(schema->second, topic, "protobuf"));
    channel = channel_ids_.emplace(topic, id).first;
  }
  const auto time = static_cast<uint64_t>(t_ns);
  return writer_->WriteMessage(channel->second, time, time, message.SerializeAsString());
}

absl::Status RunRecorder::WriteScan(const Scan& scan) { return Write(kPointsTopic, scan.t_ns, PointCloudOf(scan)); }

absl::Status RunRecorder::WriteFrame(const PerceptionFrame& frame) {
  UAVTRACK_RETURN_IF_ERROR(
      Write(kTransformTopic, frame.t_ns, SensorTransformOf(frame.t_ns, frame.sensor_id, frame.sensor_pose)));
  UAVTRACK_RETURN_IF_ERROR(Write(kDetectionsTopic, frame.t_ns, DetectionSceneOf(frame)));
  std::set<int64_t> now;
  for (const TrackEstimate& track : frame.tracks) now.insert(track.track_id);
  std::set<int64_t> ended;
  for (int64_t id : shown_tracks_) {
    if (now.count(id) == 0) ended.insert(id);
  }
  UAVTRACK_RETURN_IF_ERROR(Write(kTracksTopic, frame.t_ns, TrackSceneOf(frame.t_ns, frame.tracks, ended)));
  shown_tracks_ = std::move(now);
  return absl::OkStatus();
}

absl::Status RunRecorder::Close() { return writer_->Close(); }

}  // namespace uavtrack::viz
