// Replacing a file so that it survives the writer being killed (kill -9) or
// the machine losing power: a reader finds the old contents or the new,
// complete, never a part (POSIX rename(2) is atomic within a file system).
#ifndef UAVTRACK_IO_DURABLE_FILE_H_
#define UAVTRACK_IO_DURABLE_FILE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace uavtrack::io {

// Writes `text` to `path`.tmp (the same directory, so the same file
// system), fsyncs it, renames it over `path` and fsyncs the directory, so
// that the rename itself is on disk too. Errors name the file and the
// system's reason; the temporary file is removed after a failed write.
absl::Status ReplaceFileDurably(const std::string& path, absl::string_view text);

}  // namespace uavtrack::io

#endif  // UAVTRACK_IO_DURABLE_FILE_H_
