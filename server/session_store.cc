#include "server/session_store.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "lib/io/durable_file.h"

namespace uavtrack::server {
namespace {

constexpr char kPrefix[] = "session-";
constexpr char kSuffix[] = ".pb";

absl::Status SystemError(const std::string& what, int error) {
  return absl::Status(absl::ErrnoToStatusCode(error), absl::StrCat(what, ": ", std::strerror(error)));
}

absl::StatusOr<v1::PersistedSession> ReadSession(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return SystemError(absl::StrCat("--state_dir file ", path, ": cannot read"), errno);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  v1::PersistedSession session;
  if (!session.ParseFromString(bytes.str())) {
    return absl::DataLossError(absl::StrCat("--state_dir file ", path, ": not a stored session"));
  }
  if (session.format_version() != kPersistedSessionFormatVersion) {
    return absl::FailedPreconditionError(absl::StrCat("--state_dir file ", path, ": format_version ",
                                                      session.format_version(), "; this server reads ",
                                                      kPersistedSessionFormatVersion));
  }
  return session;
}

}  // namespace

absl::StatusOr<SessionStore> SessionStore::Open(const std::string& dir) {
  if (dir.empty()) return absl::InvalidArgumentError("--state_dir: empty path");
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) {
    return SystemError(absl::StrCat("--state_dir ", dir, ": cannot make"), errno);
  }
  struct stat info;
  if (::stat(dir.c_str(), &info) != 0) return SystemError(absl::StrCat("--state_dir ", dir), errno);
  if (!S_ISDIR(info.st_mode)) return absl::InvalidArgumentError(absl::StrCat("--state_dir ", dir, ": not a directory"));
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    return SystemError(absl::StrCat("--state_dir ", dir, ": cannot write"), errno);
  }
  return SessionStore(dir);
}

std::string SessionStore::PathOf(absl::string_view session_id) const {
  return absl::StrCat(dir_, "/", kPrefix, absl::BytesToHexString(session_id), kSuffix);
}

absl::Status SessionStore::Save(const v1::PersistedSession& session) const {
  std::string bytes;
  if (!session.SerializeToString(&bytes)) {
    return absl::InternalError(absl::StrCat("session ", session.session_id(), ": cannot serialize its state"));
  }
  return io::ReplaceFileDurably(PathOf(session.session_id()), bytes);
}

absl::Status SessionStore::Remove(absl::string_view session_id) const {
  const std::string path = PathOf(session_id);
  if (std::remove(path.c_str()) != 0 && errno != ENOENT) {
    return SystemError(absl::StrCat("--state_dir file ", path, ": cannot remove"), errno);
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<v1::PersistedSession>> SessionStore::LoadAll() const {
  DIR* listing = ::opendir(dir_.c_str());
  if (listing == nullptr) return SystemError(absl::StrCat("--state_dir ", dir_, ": cannot list"), errno);
  std::vector<std::string> names;
  while (const dirent* entry = ::readdir(listing)) {
    const absl::string_view name = entry->d_name;
    if (absl::StartsWith(name, kPrefix) && absl::EndsWith(name, kSuffix)) names.emplace_back(name);
  }
  ::closedir(listing);
  std::sort(names.begin(), names.end());
  std::vector<v1::PersistedSession> sessions;
  for (const std::string& name : names) {
    absl::StatusOr<v1::PersistedSession> session = ReadSession(absl::StrCat(dir_, "/", name));
    if (!session.ok()) return session.status();
    sessions.push_back(*std::move(session));
  }
  return sessions;
}

}  // namespace uavtrack::server
