#include "client/station/web_map_state.h"

#include <Eigen/Geometry>
#include <cmath>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/io/text_file.h"
#include "lib/wire/frame_codec.h"

namespace uavtrack::client {
namespace {

// A JSON string (RFC 8259 Sec. 7): quotes, backslashes and control
// characters escaped.
void AppendString(std::string* out, absl::string_view text) {
  out->push_back('"');
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out->push_back('\\');
      out->push_back(c);
    } else if (static_cast<unsigned char>(c) < 0x20) {
      absl::StrAppendFormat(out, "\\u%04x", static_cast<unsigned char>(c));
    } else {
      out->push_back(c);
    }
  }
  out->push_back('"');
}

// The shortest text that reads back as the same double (so the page shows
// what the CSV holds); null for what JSON cannot carry (RFC 8259 Sec. 6).
void AppendNumber(std::string* out, double value) {
  absl::StrAppend(out, std::isfinite(value) ? io::FormatDouble(value) : "null");
}

void AppendNumbers(std::string* out, std::initializer_list<double> values) {
  out->push_back('[');
  bool first = true;
  for (const double v : values) {
    if (!first) out->push_back(',');
    first = false;
    AppendNumber(out, v);
  }
  out->push_back(']');
}

// The heading of the sensor: its x axis projected on G's ground plane,
// counter-clockwise from G's x axis.
double YawOf(const v1::Pose& pose) {
  Eigen::Quaterniond q(pose.qw(), pose.qx(), pose.qy(), pose.qz());
  if (q.norm() < 1e-9) return 0.0;
  const Eigen::Vector3d x = q.normalized() * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

void AppendStats(std::string* out, const v1::SessionStatsMessage& s) {
  absl::StrAppend(out, "{\"scans\":", s.scans(), ",\"frames\":", s.frames(), ",\"detections\":", s.detections(),
                  ",\"rejected_scans\":", s.rejected_scans(), ",\"late_scans\":", s.late_scans(),
                  ",\"frames_dropped_for_subscribers\":", s.frames_dropped_for_subscribers(),
                  ",\"subscribers\":", s.subscribers(), ",\"sensors\":", s.sensors(),
                  ",\"live_tracks\":", s.live_tracks(), ",\"processing_us_p50\":");
  AppendNumber(out, s.processing_us_p50());
  absl::StrAppend(out, ",\"processing_us_p99\":");
  AppendNumber(out, s.processing_us_p99());
  out->push_back('}');
}

double Seconds(int64_t ns) { return static_cast<double>(ns) / 1e9; }

// Wall-clock seconds since a session's latest frame; null before its first.
void AppendSinceFrame(std::string* out, bool any_frame, absl::Time last_frame, absl::Time now) {
  if (any_frame) {
    AppendNumber(out, absl::ToDoubleSeconds(now - last_frame));
  } else {
    absl::StrAppend(out, "null");
  }
}

}  // namespace

WebMapState::WebMapState(absl::Duration trail) : trail_(trail) {}

void WebMapState::Receive(const std::string& session, const v1::TrackFrame& frame) {
  Session& s = sessions_[session];
  s.sensors[frame.sensor_id()] = frame.sensor_pose();
  s.station_dropped += frame.dropped_before();
}

std::string WebMapState::Take(const std::string& session, const v1::TrackFrame& frame, absl::Time now) {
  Session& s = sessions_[session];
  s.any_frame = true;
  s.t_ns = frame.t_ns();
  s.last_frame_wall = now;
  s.tracks = wire::DecodeTracks(frame);
  Remember(s);
  std::string out = "{";
  AppendFrameBody(&out, session, s);
  out.push_back('}');
  return out;
}

// The first sight and the trail of every live track; what fell out of the
// trail window is forgotten, and so is a gone track with no trail left.
void WebMapState::Remember(Session& s) const {
  std::set<int64_t> live;
  for (const TrackEstimate& t : s.tracks) {
    live.insert(t.track_id);
    auto [it, first] = s.history.try_emplace(t.track_id);
    TrackHistory& h = it->second;
    if (first) {
      h.first_seen_ns = s.t_ns;
      h.start_x = t.position.x();
      h.start_y = t.position.y();
    }
    h.trail.push_back({s.t_ns, t.position.x(), t.position.y()});
  }
  const int64_t window_ns = absl::ToInt64Nanoseconds(trail_);
  for (auto it = s.history.begin(); it != s.history.end();) {
    std::deque<TrailPoint>& trail = it->second.trail;
    while (!trail.empty() && (s.t_ns - trail.front().t_ns > window_ns || trail.size() > kMaxTrailPoints)) {
      trail.pop_front();
    }
    it = trail.empty() && live.count(it->first) == 0 ? s.history.erase(it) : std::next(it);
  }
}

// "session", "t_ns", "sensors", "tracks" and "station_dropped": a frame
// event, and the start of a session in the snapshot.
void WebMapState::AppendFrameBody(std::string* out, const std::string& id, const Session& s) const {
  absl::StrAppend(out, "\"session\":");
  AppendString(out, id);
  // int64 nanoseconds as a string: a JavaScript number is exact only to
  // 2^53 (ECMA-262 Sec. 6.1.6.1), 104 days of nanoseconds.
  absl::StrAppend(out, ",\"t_ns\":", s.any_frame ? absl::StrCat("\"", s.t_ns, "\"") : "null", ",\"sensors\":[");
  bool first = true;
  for (const auto& [sensor, pose] : s.sensors) {
    absl::StrAppend(out, first ? "" : ",", "{\"sensor_id\":");
    first = false;
    AppendString(out, sensor);
    absl::StrAppend(out, ",\"position\":");
    AppendNumbers(out, {pose.x(), pose.y(), pose.z()});
    absl::StrAppend(out, ",\"yaw_rad\":");
    AppendNumber(out, YawOf(pose));
    out->push_back('}');
  }
  absl::StrAppend(out, "],\"tracks\":[");
  first = true;
  for (const TrackEstimate& t : s.tracks) {
    const TrackHistory& h = s.history.at(t.track_id);
    absl::StrAppend(out, first ? "" : ",", "{\"id\":", t.track_id, ",\"status\":\"", TrackStatusName(t.status),
                    "\",\"position\":");
    first = false;
    AppendNumbers(out, {t.position.x(), t.position.y(), t.position.z()});
    absl::StrAppend(out, ",\"velocity\":");
    AppendNumbers(out, {t.velocity.x(), t.velocity.y(), t.velocity.z()});
    absl::StrAppend(out, ",\"cov_xy\":");
    const Eigen::Matrix2d xy = t.covariance.topLeftCorner<2, 2>();
    if (xy.isZero(0.0)) {
      absl::StrAppend(out, "null");
    } else {
      AppendNumbers(out, {xy(0, 0), xy(0, 1), xy(1, 1)});
    }
    absl::StrAppend(out, ",\"age_s\":");
    AppendNumber(out, Seconds(s.t_ns - h.first_seen_ns));
    absl::StrAppend(out, ",\"start\":");
    AppendNumbers(out, {h.start_x, h.start_y});
    out->push_back('}');
  }
  absl::StrAppend(out, "],\"station_dropped\":", s.station_dropped);
}

std::string WebMapState::SetStats(const std::string& session, const v1::SessionStatsMessage& stats) {
  sessions_[session].stats = stats;
  std::string out = "{\"session\":";
  AppendString(&out, session);
  absl::StrAppend(&out, ",\"stats\":");
  AppendStats(&out, stats);
  out.push_back('}');
  return out;
}

std::string WebMapState::End(const std::string& session) {
  sessions_[session].ended = true;
  std::string out = "{\"session\":";
  AppendString(&out, session);
  out.push_back('}');
  return out;
}

std::string WebMapState::Heartbeat(absl::Time now) const {
  std::string out = "{\"sessions\":[";
  bool first = true;
  for (const auto& [id, s] : sessions_) {
    absl::StrAppend(&out, first ? "" : ",", "{\"session\":");
    first = false;
    AppendString(&out, id);
    absl::StrAppend(&out, ",\"since_frame_s\":");
    AppendSinceFrame(&out, s.any_frame, s.last_frame_wall, now);
    absl::StrAppend(&out, ",\"ended\":", s.ended ? "true" : "false", "}");
  }
  out += "]}";
  return out;
}

std::string WebMapState::Snapshot(absl::Time now) const {
  std::string out = "{\"trail_s\":";
  AppendNumber(&out, absl::ToDoubleSeconds(trail_));
  absl::StrAppend(&out, ",\"sessions\":[");
  bool first = true;
  for (const auto& [id, s] : sessions_) {
    if (!first) out.push_back(',');
    first = false;
    AppendSession(&out, id, s, now);
  }
  out += "]}";
  return out;
}

void WebMapState::AppendSession(std::string* out, const std::string& id, const Session& s, absl::Time now) const {
  out->push_back('{');
  AppendFrameBody(out, id, s);
  absl::StrAppend(out, ",\"ended\":", s.ended ? "true" : "false", ",\"since_frame_s\":");
  AppendSinceFrame(out, s.any_frame, s.last_frame_wall, now);
  absl::StrAppend(out, ",\"stats\":");
  if (s.stats.has_value()) {
    AppendStats(out, *s.stats);
  } else {
    absl::StrAppend(out, "null");
  }
  // Oldest point first, each as seconds before t_ns and x, y.
  absl::StrAppend(out, ",\"trails\":[");
  bool first = true;
  for (const auto& [track_id, h] : s.history) {
    absl::StrAppend(out, first ? "" : ",", "{\"id\":", track_id, ",\"points\":[");
    first = false;
    for (size_t i = 0; i < h.trail.size(); ++i) {
      if (i > 0) out->push_back(',');
      AppendNumbers(out, {Seconds(s.t_ns - h.trail[i].t_ns), h.trail[i].x, h.trail[i].y});
    }
    out->push_back(']');
    out->push_back('}');
  }
  out->push_back(']');
  out->push_back('}');
}

}  // namespace uavtrack::client
