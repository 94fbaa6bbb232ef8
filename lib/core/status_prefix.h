// Errors that name where they come from: the same status with "prefix: "
// before its message (a file's path, a scenario's name).
#ifndef UAVTRACK_CORE_STATUS_PREFIX_H_
#define UAVTRACK_CORE_STATUS_PREFIX_H_

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace uavtrack {

// An OK status stays OK; any other keeps its code.
inline absl::Status WithPrefix(absl::string_view prefix, const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(prefix, ": ", status.message()));
}

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_STATUS_PREFIX_H_
