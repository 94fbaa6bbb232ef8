// The sessions a server keeps on disk with --state_dir, one file per
// session (a PersistedSession, proto/uavtrack/v1/persisted_session.proto),
// replaced atomically at every checkpoint so that a server killed at any
// moment (SIGKILL, power) leaves each file at its last checkpoint or the one
// before, never a part (lib/io/durable_file.h). A restarted server reads
// them all back and serves the sessions again, with the same ids and tokens.
// Thread-safe: the files are independent, and each session writes its own.
#ifndef UAVTRACK_SERVER_SESSION_STORE_H_
#define UAVTRACK_SERVER_SESSION_STORE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "uavtrack/v1/persisted_session.pb.h"

namespace uavtrack::server {

// PersistedSession.format_version of the files this build writes, the only
// one it reads. The session state inside has its own version
// (lib/session/session_checkpoint.h).
inline constexpr uint32_t kPersistedSessionFormatVersion = 1;

class SessionStore {
 public:
  // The store in `dir`, made (one level) when missing. InvalidArgument for
  // an empty path; the system's reason, naming the directory, when it is not
  // a directory or cannot be written.
  static absl::StatusOr<SessionStore> Open(const std::string& dir);

  // Replaces the session's file with `session` (its session_id names it).
  absl::Status Save(const v1::PersistedSession& session) const;
  // Removes the session's file (a closed or expired session); OK when there
  // is none.
  absl::Status Remove(absl::string_view session_id) const;
  // Every stored session, by file name. A file that cannot be read, is no
  // PersistedSession or is of another version is an error naming it: a
  // server must not start without a session it was asked to keep. The
  // temporary files of an interrupted write are ignored (the session's own
  // file is complete).
  absl::StatusOr<std::vector<v1::PersistedSession>> LoadAll() const;

  // The file that holds `session_id`: "session-<hex of the id>.pb", so that
  // any id (its "@" and ":" too) makes one plain file name.
  std::string PathOf(absl::string_view session_id) const;
  const std::string& dir() const { return dir_; }

 private:
  explicit SessionStore(std::string dir) : dir_(std::move(dir)) {}

  std::string dir_;
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_SESSION_STORE_H_
