// Early-return helpers for absl::Status and absl::StatusOr, the error channel
// of every library API in uavtrack (exceptions never cross a library API).
#ifndef UAVTRACK_CORE_STATUS_MACROS_H_
#define UAVTRACK_CORE_STATUS_MACROS_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"

// Returns the status of `expr` from the enclosing function if it is not OK.
#define UAVTRACK_RETURN_IF_ERROR(expr)                 \
  do {                                                 \
    ::absl::Status uavtrack_status_ = (expr);          \
    if (!uavtrack_status_.ok()) return uavtrack_status_; \
  } while (0)

#define UAVTRACK_STATUS_CONCAT_INNER_(a, b) a##b
#define UAVTRACK_STATUS_CONCAT_(a, b) UAVTRACK_STATUS_CONCAT_INNER_(a, b)

// Evaluates `rexpr` (an absl::StatusOr<T>); on error returns its status, else
// moves the value into `lhs`, which may be a declaration (`auto x`).
#define UAVTRACK_ASSIGN_OR_RETURN(lhs, rexpr)                                   \
  UAVTRACK_ASSIGN_OR_RETURN_IMPL_(                                              \
      UAVTRACK_STATUS_CONCAT_(uavtrack_statusor_, __LINE__), lhs, rexpr)

#define UAVTRACK_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, rexpr) \
  auto statusor = (rexpr);                                    \
  if (!statusor.ok()) return statusor.status();               \
  lhs = std::move(statusor).value()

#endif  // UAVTRACK_CORE_STATUS_MACROS_H_
