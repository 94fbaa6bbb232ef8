// The ground station's track files: the tools' track CSV and JSON lines
// (docs/formats.md has both), written as the frames arrive. Each frame's
// lines go to the file in one write(2), so they reach the kernel at once
// and whole: a station killed (even by SIGKILL) leaves files that read back,
// with every frame written before it died; only a power cut can lose what
// the kernel had not yet put on the disk.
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

// Every track row (all statuses) of the frames the board takes, as the
// track CSV: the header when the file is created at its session's first
// frame, then each frame's rows. A file per session when `several`; else
// one file, which a replacing session (the ticket re-read after a server
// restart) continues, unless its times start before the file's last row:
// then that session writes PathForSession(path, session, true), so that
// every file stays in time order. A row the CSV cannot hold (a non-finite
// value, an id twice in one frame) is left out and reported.
std::unique_ptr<FrameSink> MakeCsvOutput(std::string path, bool several);
// One JSON object per track per frame the board takes; an error when the
// file cannot be created.
absl::StatusOr<std::unique_ptr<FrameSink>> MakeJsonlOutput(const std::string& path);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_FILE_OUTPUTS_H_
