#include "client/station/file_outputs.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "lib/io/track_file.h"
#include "lib/wire/frame_codec.h"

namespace uavtrack::client {

std::string PathForSession(const std::string& path, const std::string& session, bool several) {
  if (!several) return path;
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? path + "-" + session : path.substr(0, dot) + "-" + session + path.substr(dot);
}

namespace {

// A file written by whole records: each Append is one write(2) (continued
// only after a short write), unbuffered in the process.
class RecordFile {
 public:
  // Created empty (truncated); `flag` names the flag in errors.
  static absl::StatusOr<std::unique_ptr<RecordFile>> Create(const std::string& path, const std::string& flag) {
    const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
      return absl::PermissionDeniedError(absl::StrCat("cannot create ", path, " (", flag, "): ", strerror(errno)));
    return std::unique_ptr<RecordFile>(new RecordFile(path, fd));
  }
  RecordFile(const RecordFile&) = delete;
  RecordFile& operator=(const RecordFile&) = delete;
  ~RecordFile() { close(fd_); }

  absl::Status Append(absl::string_view text) {
    while (!text.empty()) {
      const ssize_t n = write(fd_, text.data(), text.size());
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return absl::DataLossError(absl::StrCat("cannot write ", path_, ": ", strerror(errno)));
      text.remove_prefix(static_cast<size_t>(n));
    }
    return absl::OkStatus();
  }

 private:
  RecordFile(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  const std::string path_;
  const int fd_;
};

class CsvOutput : public FrameSink {
 public:
  CsvOutput(std::string path, bool several) : path_(std::move(path)), several_(several) {}

  absl::Status Took(const std::string& session, const v1::TrackFrame& frame, const TrackBoard& /*board*/) override {
    std::string text;
    absl::StatusOr<CsvFile*> file = FileFor(session, frame.t_ns(), text);
    if (!file.ok()) return file.status();
    absl::Status refused;
    std::set<int64_t> ids;
    for (const TrackEstimate& t : wire::DecodeTracks(frame)) {
      if (!t.position.allFinite() || !t.velocity.allFinite() || !ids.insert(t.track_id).second) {
        refused = absl::InvalidArgumentError(absl::StrCat((*file)->path, ": left out track ", t.track_id, " at t_ns ",
                                                          t.t_ns, " (not finite, or twice in one frame)"));
        continue;
      }
      absl::StrAppend(&text, io::FormatTrackRow(t), "\n");
    }
    (*file)->last_t_ns = frame.t_ns();
    if (absl::Status s = (*file)->file->Append(text); !s.ok()) return s;
    return refused;
  }

 private:
  struct CsvFile {
    std::string path;
    std::unique_ptr<RecordFile> file;
    int64_t last_t_ns = 0;
  };

  // The file of `session`, created at its first frame (at `t_ns`) with the
  // header put in `text`.
  absl::StatusOr<CsvFile*> FileFor(const std::string& session, int64_t t_ns, std::string& text) {
    if (const auto it = of_session_.find(session); it != of_session_.end()) return it->second;
    std::string path = PathForSession(path_, session, several_);
    if (const auto it = files_.find(path); it != files_.end()) {
      if (it->second.last_t_ns < t_ns) return of_session_[session] = &it->second;
      path = PathForSession(path_, session, true);  // times going back: a file of its own
    }
    absl::StatusOr<std::unique_ptr<RecordFile>> created = RecordFile::Create(path, "--csv");
    if (!created.ok()) return created.status();
    CsvFile& file = files_[path];
    file.path = path;
    file.file = *std::move(created);
    text = absl::StrCat(io::kTrackHeader, "\n");
    return of_session_[session] = &file;
  }

  const std::string path_;
  const bool several_;
  std::map<std::string, CsvFile> files_;        // by path
  std::map<std::string, CsvFile*> of_session_;  // by session id
};

class JsonlOutput : public FrameSink {
 public:
  explicit JsonlOutput(std::unique_ptr<RecordFile> file) : file_(std::move(file)) {}

  absl::Status Took(const std::string& session, const v1::TrackFrame& frame, const TrackBoard& /*board*/) override {
    return file_->Append(TrackBoard::JsonLines(session, frame));
  }

 private:
  std::unique_ptr<RecordFile> file_;
};

}  // namespace

std::unique_ptr<FrameSink> MakeCsvOutput(std::string path, bool several) {
  return std::make_unique<CsvOutput>(std::move(path), several);
}

absl::StatusOr<std::unique_ptr<FrameSink>> MakeJsonlOutput(const std::string& path) {
  absl::StatusOr<std::unique_ptr<RecordFile>> file = RecordFile::Create(path, "--jsonl");
  if (!file.ok()) return file.status();
  return std::make_unique<JsonlOutput>(*std::move(file));
}

}  // namespace uavtrack::client
