#include "lib/rosbag/bag_log.h"

#include <algorithm>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "lib/core/status_macros.h"
#include "lib/core/status_prefix.h"
#include "lib/core/trajectory.h"
#include "lib/rosbag/tf_tree.h"
#include "lib/rosmsg/decode.h"

namespace uavtrack::rosbag {
namespace {

rosmsg::Encoding SchemaEncoding(MessageEncoding encoding) {
  return encoding == MessageEncoding::kCdr ? rosmsg::Encoding::kCdr : rosmsg::Encoding::kRos1;
}

absl::StatusOr<rosmsg::MessageSchema> SchemaOf(const MessageStore& store, size_t topic_index) {
  const Topic& topic = store.topics()[topic_index];
  absl::StatusOr<rosmsg::MessageSchema> schema =
      rosmsg::MessageSchema::Parse(topic.type, topic.definition, SchemaEncoding(topic.encoding));
  if (!schema.ok()) return WithPrefix(absl::StrCat(store.path(), ": ", topic.name), schema.status());
  return schema;
}

// "FILE: TOPIC, message at offset N" for a message's decoding error.
std::string Where(const MessageStore& store, const MessageRef& ref) {
  return absl::StrCat(store.path(), ": ", store.topics()[ref.topic].name, ", message at offset ", ref.offset);
}

// Every transform on `topic_indices`, in log-time order. A message whose
// content does not decode (a zero quaternion in one tf message) is skipped
// and counted in `notes`, so that one bad sample does not refuse the whole
// recording; a store's read error ends the reading.
absl::StatusOr<std::vector<std::pair<size_t, rosmsg::StampedTransform>>> ReadTransforms(
    const MessageStore& store, const std::vector<size_t>& topic_indices, std::vector<std::string>& notes) {
  std::vector<rosmsg::MessageSchema> schemas;
  std::vector<size_t> schema_of(store.topics().size(), 0);
  for (size_t i : topic_indices) {
    UAVTRACK_ASSIGN_OR_RETURN(rosmsg::MessageSchema schema, SchemaOf(store, i));
    schema_of[i] = schemas.size();
    schemas.push_back(std::move(schema));
  }
  std::vector<std::pair<size_t, rosmsg::StampedTransform>> out;
  size_t skipped = 0;
  absl::Status first_skipped;
  UAVTRACK_RETURN_IF_ERROR(store.ForEachMessage(
      topic_indices, [&](const MessageRef& ref, absl::Span<const uint8_t> bytes) -> absl::Status {
        absl::StatusOr<std::vector<rosmsg::StampedTransform>> transforms =
            rosmsg::DecodeTransforms(schemas[schema_of[ref.topic]], bytes);
        if (absl::IsInvalidArgument(transforms.status())) {
          if (skipped++ == 0) first_skipped = WithPrefix(Where(store, ref), transforms.status());
          return absl::OkStatus();
        }
        if (!transforms.ok()) return WithPrefix(Where(store, ref), transforms.status());
        for (rosmsg::StampedTransform& t : *transforms) out.emplace_back(ref.topic, std::move(t));
        return absl::OkStatus();
      }));
  if (skipped > 0) {
    notes.push_back(absl::StrCat(skipped, " pose messages skipped, not decodable (first: ", first_skipped.message(),
                                 ")"));
  }
  return out;
}

// One pose topic's messages as a trajectory.
absl::StatusOr<Trajectory> TopicTrajectory(const MessageStore& store, size_t topic_index,
                                           std::vector<std::string>& notes) {
  UAVTRACK_ASSIGN_OR_RETURN(auto transforms, ReadTransforms(store, {topic_index}, notes));
  std::vector<StampedPose> samples;
  samples.reserve(transforms.size());
  for (const auto& [topic, t] : transforms) samples.push_back({t.t_ns, t.pose});
  absl::StatusOr<Trajectory> trajectory = TrajectoryFromStamped(std::move(samples));
  if (!trajectory.ok()) return WithPrefix(absl::StrCat(store.path(), ": ", store.topics()[topic_index].name),
                                          trajectory.status());
  return trajectory;
}

}  // namespace

absl::StatusOr<std::unique_ptr<BagLog>> BagLog::Open(std::unique_ptr<MessageStore> store,
                                                     const BagLogOptions& options) {
  UAVTRACK_ASSIGN_OR_RETURN(ChosenTopics chosen, ChooseTopics(*store, options.topics, options.fixed_pose.has_value()));
  std::unique_ptr<BagLog> log(new BagLog(std::move(store)));
  const std::vector<Topic>& topics = log->store_->topics();
  log->points_topic_index_ = chosen.points;
  log->points_topic_ = topics[chosen.points].name;
  log->pose_topic_indices_ = chosen.pose;
  log->pose_from_tf_ = chosen.pose_from_tf;
  if (chosen.pose_from_tf) {
    log->pose_topic_ = "tf";
  } else if (!chosen.pose.empty()) {
    log->pose_topic_ = topics[chosen.pose.front()].name;
  }
  log->truth_topic_indices_ = chosen.truth;
  for (size_t i : chosen.truth) log->truth_topics_.push_back(topics[i].name);
  log->notes_ = std::move(chosen.notes);
  UAVTRACK_ASSIGN_OR_RETURN(log->points_schema_, SchemaOf(*log->store_, chosen.points));
  UAVTRACK_RETURN_IF_ERROR(log->IndexScans(options));
  UAVTRACK_RETURN_IF_ERROR(log->AttachPoses(options));
  UAVTRACK_RETURN_IF_ERROR(log->AttachTruth());
  return log;
}

absl::Status BagLog::IndexScans(const BagLogOptions& options) {
  bool first = true;
  UAVTRACK_RETURN_IF_ERROR(store_->ForEachMessage(
      {points_topic_index_}, [&](const MessageRef& ref, absl::Span<const uint8_t> bytes) -> absl::Status {
        absl::StatusOr<int64_t> stamp = rosmsg::DecodeHeaderStampNs(*points_schema_, bytes);
        if (!stamp.ok()) return WithPrefix(Where(*store_, ref), stamp.status());
        if (first) {  // the frame the points are in: where tf must lead
          absl::StatusOr<rosmsg::PointsMessage> points = rosmsg::DecodePoints(*points_schema_, bytes);
          if (!points.ok()) return WithPrefix(Where(*store_, ref), points.status());
          points_frame_ = points->frame_id;
          first = false;
        }
        scans_.push_back({*stamp, ref, Pose{}});
        return absl::OkStatus();
      }));
  if (scans_.empty()) return absl::InvalidArgumentError(absl::StrCat(path(), ": ", points_topic_, " has no messages"));
  std::stable_sort(scans_.begin(), scans_.end(),
                   [](const IndexedScan& a, const IndexedScan& b) { return a.t_ns < b.t_ns; });
  const size_t before = scans_.size();
  scans_.erase(std::unique(scans_.begin(), scans_.end(),
                           [](const IndexedScan& a, const IndexedScan& b) { return a.t_ns == b.t_ns; }),
               scans_.end());
  if (scans_.size() < before) {
    notes_.push_back(absl::StrCat(before - scans_.size(), " scans of ", points_topic_,
                                  " repeat an earlier scan's stamp and were skipped"));
  }
  return ApplyWindow(options);
}

absl::Status BagLog::ApplyWindow(const BagLogOptions& options) {
  if (options.start_ns < 0 || options.duration_ns < 0) {
    return absl::InvalidArgumentError(absl::StrCat(path(), ": --start and --duration must not be negative"));
  }
  const int64_t from = scans_.front().t_ns + options.start_ns;
  const int64_t to = options.duration_ns > 0 ? from + options.duration_ns : INT64_MAX;
  scans_.erase(std::remove_if(scans_.begin(), scans_.end(),
                              [&](const IndexedScan& s) { return s.t_ns < from || s.t_ns >= to; }),
               scans_.end());
  if (scans_.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path(), ": no scan of ", points_topic_,
                                                   " in the window --start/--duration gives"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::function<absl::StatusOr<Pose>(int64_t)>> BagLog::PoseSource(const BagLogOptions& options) {
  if (options.fixed_pose) {
    UAVTRACK_RETURN_IF_ERROR(CheckPose(*options.fixed_pose));
    return [pose = *options.fixed_pose](int64_t) -> absl::StatusOr<Pose> { return pose; };
  }
  if (!pose_from_tf_) {
    UAVTRACK_ASSIGN_OR_RETURN(Trajectory trajectory, TopicTrajectory(*store_, pose_topic_indices_.front(), notes_));
    return [trajectory = std::move(trajectory)](int64_t t_ns) { return trajectory.At(t_ns); };
  }
  UAVTRACK_ASSIGN_OR_RETURN(auto transforms, ReadTransforms(*store_, pose_topic_indices_, notes_));
  auto tree = std::make_shared<TfTree>();
  for (const auto& [topic, t] : transforms) tree->Add(t, IsStaticTf(store_->topics()[topic]));
  UAVTRACK_RETURN_IF_ERROR(WithPrefix(path(), tree->Finish()));
  if (points_frame_.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path(), ": ", points_topic_,
                                                   " names no frame_id, so tf cannot give its pose"));
  }
  pose_topic_ = absl::StrCat("tf (", tree->RootOf(points_frame_), " -> ", points_frame_, ")");
  return [tree, frame = points_frame_](int64_t t_ns) { return tree->PoseInRoot(frame, t_ns); };
}

absl::Status BagLog::AttachPoses(const BagLogOptions& options) {
  UAVTRACK_ASSIGN_OR_RETURN(auto pose_at, PoseSource(options));
  std::vector<IndexedScan> kept;
  kept.reserve(scans_.size());
  absl::Status first_miss;
  for (IndexedScan& scan : scans_) {
    absl::StatusOr<Pose> pose = pose_at(scan.t_ns);
    if (!pose.ok()) {
      if (first_miss.ok()) first_miss = pose.status();
      continue;
    }
    scan.pose = options.extrinsic ? ComposePoses(*pose, *options.extrinsic) : *pose;
    kept.push_back(scan);
  }
  if (kept.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path(), ": no scan of ", points_topic_, " has a pose from ",
                                                   pose_topic_, ": ", first_miss.message()));
  }
  if (kept.size() < scans_.size()) {
    notes_.push_back(absl::StrCat(scans_.size() - kept.size(), " of ", scans_.size(), " scans skipped: no pose from ",
                                  pose_topic_, " at their time (first: ", first_miss.message(), ")"));
  }
  scans_ = std::move(kept);
  return absl::OkStatus();
}

absl::Status BagLog::AttachTruth() {
  truth_range_.assign(scans_.size(), {0, 0});
  if (truth_topic_indices_.empty()) return absl::OkStatus();
  std::vector<Trajectory> targets;
  for (size_t i : truth_topic_indices_) {
    UAVTRACK_ASSIGN_OR_RETURN(Trajectory trajectory, TopicTrajectory(*store_, i, notes_));
    targets.push_back(std::move(trajectory));
  }
  for (size_t s = 0; s < scans_.size(); ++s) {
    truth_range_[s].first = truth_.size();
    for (size_t k = 0; k < targets.size(); ++k) {
      absl::StatusOr<Pose> at = targets[k].At(scans_[s].t_ns);
      if (!at.ok()) continue;
      // Motion capture does not know what the LiDAR can see: every target it
      // tracks counts as visible.
      truth_.push_back({scans_[s].t_ns, static_cast<int64_t>(k + 1), at->position, true});
    }
    truth_range_[s].second = truth_.size();
  }
  return absl::OkStatus();
}

absl::StatusOr<Scan> BagLog::ReadScan(size_t i) const {
  const MessageRef& ref = scans_[i].ref;
  absl::MutexLock lock(&buffer_mutex_);
  UAVTRACK_RETURN_IF_ERROR(store_->ReadMessage(ref, buffer_));
  absl::StatusOr<rosmsg::PointsMessage> points = rosmsg::DecodePoints(*points_schema_, buffer_);
  if (!points.ok()) return WithPrefix(Where(*store_, ref), points.status());
  points->scan.sensor_id.clear();
  return std::move(points->scan);
}

std::vector<std::string> BagLog::Notes() const {
  std::vector<std::string> notes = {absl::StrCat(
      std::string(store_->format()), ": points from ", points_topic_, ", pose from ",
      pose_topic_.empty() ? "--fixed_pose" : pose_topic_,
      truth_topics_.empty() ? ", no ground truth" : absl::StrCat(", ground truth from ", absl::StrJoin(truth_topics_, ", ")))};
  notes.insert(notes.end(), notes_.begin(), notes_.end());
  return notes;
}

absl::Span<const TargetTruth> BagLog::TruthAt(size_t i) const {
  const auto [begin, end] = truth_range_[i];
  return absl::MakeConstSpan(truth_).subspan(begin, end - begin);
}

}  // namespace uavtrack::rosbag
