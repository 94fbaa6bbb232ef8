// Time in uavtrack: every timestamp is int64 nanoseconds (a scan's t_ns, a
// track's last hit); durations in filters and configs are seconds.
#ifndef UAVTRACK_CORE_TIME_H_
#define UAVTRACK_CORE_TIME_H_

#include <cstdint>

namespace uavtrack {

inline constexpr double kNanosecondsPerSecond = 1e9;

// t_ns - since_ns in seconds.
inline double SecondsSince(int64_t since_ns, int64_t t_ns) {
  return static_cast<double>(t_ns - since_ns) / kNanosecondsPerSecond;
}

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_TIME_H_
