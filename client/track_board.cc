#include "client/track_board.h"

#include "absl/strings/str_format.h"
#include "lib/wire/frame_codec.h"

namespace uavtrack::client {

bool TrackBoard::Update(const std::string& session, const v1::TrackFrame& frame) {
  SessionState& state = sessions_[session];
  if (state.any && frame.t_ns() <= state.latest_t_ns) return false;
  state.any = true;
  state.latest_t_ns = frame.t_ns();
  state.latest = wire::DecodeTracks(frame);
  state.sensor_position = Eigen::Vector3d(frame.sensor_pose().x(), frame.sensor_pose().y(), frame.sensor_pose().z());
  for (const TrackEstimate& t : state.latest) {
    state.first_seen_ns.emplace(t.track_id, t.t_ns);
    if (keep_rows_) state.rows.push_back(t);
  }
  return true;
}

std::vector<TrackBoard::LatestTrack> TrackBoard::Latest(const std::string& session) const {
  std::vector<LatestTrack> out;
  const auto it = sessions_.find(session);
  if (it == sessions_.end()) return out;
  const SessionState& state = it->second;
  for (const TrackEstimate& t : state.latest) {
    out.push_back(
        {t, (t.position - state.sensor_position).norm(), (t.t_ns - state.first_seen_ns.at(t.track_id)) * 1e-9});
  }
  return out;
}

const std::vector<TrackEstimate>& TrackBoard::rows(const std::string& session) const {
  static const std::vector<TrackEstimate> kNone;
  const auto it = sessions_.find(session);
  return it == sessions_.end() ? kNone : it->second.rows;
}

std::vector<std::string> TrackBoard::sessions() const {
  std::vector<std::string> out;
  for (const auto& [session, state] : sessions_) out.push_back(session);
  return out;
}

std::string TrackBoard::JsonLines(const std::string& session, const v1::TrackFrame& frame) {
  std::string out;
  for (const TrackEstimate& t : wire::DecodeTracks(frame)) {
    absl::StrAppendFormat(&out,
                          "{\"session\":\"%s\",\"t_ns\":%d,\"track_id\":%d,\"status\":\"%s\","
                          "\"position\":[%.17g,%.17g,%.17g],\"velocity\":[%.17g,%.17g,%.17g]}\n",
                          session, t.t_ns, t.track_id, TrackStatusName(t.status), t.position.x(), t.position.y(),
                          t.position.z(), t.velocity.x(), t.velocity.y(), t.velocity.z());
  }
  return out;
}

}  // namespace uavtrack::client
