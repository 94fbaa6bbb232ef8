// The ground station's track files: the tools' track CSV and JSON lines
// (docs/formats.md has both).
#ifndef UAVTRACK_CLIENT_STATION_FILE_OUTPUTS_H_
#define UAVTRACK_CLIENT_STATION_FILE_OUTPUTS_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "client/station/frame_sink.h"

namespace uavtrack::client {

// `path` with the session id before its extension when the station follows
// several tickets (a file per session), else `path`.
std::string PathForSession(const std::string& path, const std::string& session, bool several);

// Every track row (all statuses) as the track CSV, a file per session when
// `several`, written at Close.
std::unique_ptr<FrameSink> MakeCsvOutput(std::string path, bool several);
// One JSON object per track per frame; an error when the file cannot be
// created.
absl::StatusOr<std::unique_ptr<FrameSink>> MakeJsonlOutput(const std::string& path);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_FILE_OUTPUTS_H_
