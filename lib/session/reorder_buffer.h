// Puts the scans of several sensors into one timestamp order. A session may
// track with several observer UAVs at once; their scans reach the server in
// whatever order the network delivers them, while the tracker must step
// forward in time. A scan is held until no scan of any known sensor can
// still come before it, or until it is `window` older than the newest scan
// seen (a silent sensor must not stall the others); a scan that arrives
// after scans later than it were released is late, and rejected.
#ifndef UAVTRACK_SESSION_REORDER_BUFFER_H_
#define UAVTRACK_SESSION_REORDER_BUFFER_H_

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "absl/status/status.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"
#include "uavtrack/v1/session_state.pb.h"

namespace uavtrack::session {

struct TimedScan {
  Scan scan;  // scan.sensor_id names its sensor, scan.t_ns orders it
  Pose pose;  // L in G at scan.t_ns
};

class ReorderBuffer {
 public:
  // window_ns: a negative one counts as 0, which releases every scan at once
  // (a second sensor's scan of the same instant is then late). `expected_sensors` are waited for from the
  // first scan on; any other sensor becomes known with its first scan, which
  // is late if scans after it were already released. At most
  // `max_held_points` points are held: past it the oldest instants are
  // released without waiting, so that a client cannot fill the server's
  // memory by naming a sensor that never sends.
  explicit ReorderBuffer(int64_t window_ns, const std::vector<std::string>& expected_sensors = {},
                         int64_t max_held_points = std::numeric_limits<int64_t>::max());

  // InvalidArgument when the scan is not later than the previous scan of
  // its sensor (timestamps going back); OutOfRange when it is not later than
  // a scan already released (it arrived after the window closed on it).
  // Nothing changes on an error.
  absl::Status Add(TimedScan scan);

  // The held scans that can no longer be preceded by another, in (t_ns,
  // sensor_id) order: those at or before the earliest of the sensors'
  // latest times, and those at least window_ns older than the newest scan;
  // then the oldest while more than max_held_points are held.
  std::vector<TimedScan> TakeReady();

  // Every held scan, in order (end of stream).
  std::vector<TimedScan> TakeAll();

  size_t pending() const { return held_.size(); }
  int64_t held_points() const { return held_points_; }

  // The latest time of every sensor, the newest and last released times and
  // the held scans (session_checkpoint.cc). RestoreState replaces them;
  // InvalidArgument for a malformed state (a held scan twice, points not in
  // fours, an offset count not matching the points), the buffer unchanged.
  void SaveState(v1::ReorderBufferState* state) const;
  absl::Status RestoreState(const v1::ReorderBufferState& state);

 private:
  std::vector<TimedScan> TakeUpTo(int64_t t_ns);

  int64_t window_ns_;
  int64_t max_held_points_;
  int64_t held_points_ = 0;
  // Per known sensor, its latest scan's time; nothing yet for an expected
  // sensor that has not sent one.
  std::map<std::string, std::optional<int64_t>> latest_by_sensor_;
  std::optional<int64_t> newest_;
  std::optional<int64_t> last_released_;
  // Keyed by (t_ns, sensor_id): a sensor never has two scans at one time.
  std::map<std::tuple<int64_t, std::string>, TimedScan> held_;
};

}  // namespace uavtrack::session

#endif  // UAVTRACK_SESSION_REORDER_BUFFER_H_
