#include "lib/io/durable_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace uavtrack::io {
namespace {

absl::Status SystemError(const std::string& what, int error) {
  const std::string message = absl::StrCat(what, ": ", std::strerror(error));
  return error == EACCES || error == EPERM || error == EROFS ? absl::PermissionDeniedError(message)
                                                             : absl::UnavailableError(message);
}

// Writes all of `text` to `fd` and fsyncs it; errno's value on failure, 0 on success.
int WriteAllAndSync(int fd, absl::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    text.remove_prefix(static_cast<size_t>(n));
  }
  return ::fsync(fd) == 0 ? 0 : errno;
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

absl::Status ReplaceFileDurably(const std::string& path, absl::string_view text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return SystemError(absl::StrCat(tmp, ": cannot create"), errno);
  const int write_error = WriteAllAndSync(fd, text);
  const int close_error = ::close(fd) == 0 ? 0 : errno;
  if (write_error != 0 || close_error != 0) {
    ::unlink(tmp.c_str());
    return SystemError(absl::StrCat(tmp, ": cannot write"), write_error != 0 ? write_error : close_error);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    return SystemError(absl::StrCat(path, ": cannot replace with ", tmp), error);
  }
  // The new name is durable once its directory is: fsync(2) on the file
  // alone does not cover the directory entry.
  const std::string dir = DirectoryOf(path);
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd < 0) return SystemError(absl::StrCat(dir, ": cannot open to sync ", path), errno);
  const int sync_error = ::fsync(dir_fd) == 0 ? 0 : errno;
  ::close(dir_fd);
  if (sync_error != 0) return SystemError(absl::StrCat(dir, ": cannot sync after writing ", path), sync_error);
  return absl::OkStatus();
}

}  // namespace uavtrack::io
