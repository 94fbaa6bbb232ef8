// gMock matchers for absl::Status and absl::StatusOr that print the actual
// status on failure (gMock shows absl::string_view as a list of chars).
#ifndef UAVTRACK_TESTS_TESTING_STATUS_MATCHERS_H_
#define UAVTRACK_TESTS_TESTING_STATUS_MATCHERS_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "gmock/gmock.h"

namespace uavtrack::testing_util {

inline const absl::Status& GetStatus(const absl::Status& s) { return s; }
template <typename T>
const absl::Status& GetStatus(const absl::StatusOr<T>& s) {
  return s.status();
}

// The status has `code` and its message contains `substring`.
MATCHER_P2(StatusIs, code, substring, "") {
  const absl::Status& s = GetStatus(arg);
  *result_listener << "whose status is " << s.ToString();
  return s.code() == code && std::string(s.message()).find(substring) != std::string::npos;
}

// The status is OK.
MATCHER(IsOk, "") {
  const absl::Status& s = GetStatus(arg);
  *result_listener << "whose status is " << s.ToString();
  return s.ok();
}

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_STATUS_MATCHERS_H_
