// Constants many tests use, defined once so that the test files of one binary
// can be compiled together as one translation unit (tests/CMakeLists.txt).
#ifndef UAVTRACK_TESTS_TESTING_TEST_CONSTANTS_H_
#define UAVTRACK_TESTS_TESTING_TEST_CONSTANTS_H_

#include <cstdint>
#include <limits>

namespace uavtrack::testing_util {

// Durations in nanoseconds, the unit of every timestamp in lib/.
inline constexpr int64_t kMs = 1'000'000;
inline constexpr int64_t kScanNs = 100'000'000;  // one scan at 10 Hz

inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_TEST_CONSTANTS_H_
