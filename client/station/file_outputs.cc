#include "client/station/file_outputs.h"

#include <fstream>
#include <utility>
#include <vector>

#include "lib/io/track_file.h"

namespace uavtrack::client {

std::string PathForSession(const std::string& path, const std::string& session, bool several) {
  if (!several) return path;
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? path + "-" + session : path.substr(0, dot) + "-" + session + path.substr(dot);
}

namespace {

class CsvOutput : public FrameSink {
 public:
  CsvOutput(std::string path, bool several) : path_(std::move(path)), several_(several) {}

  absl::Status Flush(const TrackBoard& board) override { return Close(board); }
  absl::Status Close(const TrackBoard& board) override {
    const std::vector<std::string> sessions = board.sessions();
    for (const std::string& s : sessions) {
      if (absl::Status st = io::WriteTrackFile(PathForSession(path_, s, several_), board.rows(s)); !st.ok()) return st;
    }
    return absl::OkStatus();
  }

 private:
  const std::string path_;
  const bool several_;
};

class JsonlOutput : public FrameSink {
 public:
  explicit JsonlOutput(std::ofstream out) : out_(std::move(out)) {}

  absl::Status Took(const std::string& session, const v1::TrackFrame& frame, const TrackBoard& /*board*/) override {
    out_ << TrackBoard::JsonLines(session, frame) << std::flush;
    return absl::OkStatus();
  }

 private:
  std::ofstream out_;
};

}  // namespace

std::unique_ptr<FrameSink> MakeCsvOutput(std::string path, bool several) {
  return std::make_unique<CsvOutput>(std::move(path), several);
}

absl::StatusOr<std::unique_ptr<FrameSink>> MakeJsonlOutput(const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) return absl::PermissionDeniedError("cannot create " + path + " (--jsonl)");
  return std::make_unique<JsonlOutput>(std::move(out));
}

}  // namespace uavtrack::client
