// The ground station's live table laid out for a terminal. One list of
// column specs gives both the header and the rows, so the two stay aligned;
// when the terminal is narrower than the whole table, columns are left out
// by a fixed priority instead of letting lines wrap.
//
// Columns, left to right, with the rank at which each is left out (1 first;
// "kept" ones never are, a screen too narrow even for them cuts the lines):
//
//   session (local part of the id, before "@")  3
//   id                                          kept
//   status                                      kept
//   x, y (m, G)                                 4
//   z (m, G)                                    2
//   vx, vy, vz (m/s, G)                         1
//   speed (m/s)                                 kept
//   range (m, from the sensor of the latest frame)  kept
//   age (s of scan time since the track was first seen)  kept
//
// The whole table is 79 characters wide: it fits 80 columns.
#ifndef UAVTRACK_CLIENT_STATION_TRACK_TABLE_H_
#define UAVTRACK_CLIENT_STATION_TRACK_TABLE_H_

#include <map>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "client/track_board.h"

namespace uavtrack::client {

// What the table shows of a session besides its tracks.
struct SessionLiveness {
  absl::Time last_frame = absl::InfinitePast();  // wall clock at its latest frame's arrival
  bool ended = false;       // the session ended, or following it failed
  bool unfollowed = false;  // the station stopped: the session may go on
};

// A session whose latest frame arrived longer ago than this is STALE: its
// feed stopped, or the server or the network did.
inline constexpr absl::Duration kStaleAfter = absl::Seconds(2);

// The screen drawn on; 0 when unknown (laid out for 80 columns, no limit
// on the rows).
struct TableScreen {
  int columns = 0;
  int rows = 0;
};

// The lines of the table, each at most `screen.columns` - 1 characters (the
// last column stays empty: a terminal may wrap on writing it), at most
// `screen.rows` of them:
//  - the header and the latest tracks of every session that has not ended,
//    confirmed ones first, then dormant, then tentative (each in session
//    and frame order);
//  - a status line per session: "session S: last frame 0.4 s ago, 3 tracks",
//    then "  STALE" when that is over kStaleAfter, or "session S: ended,
//    last frame ..." (the id without its owner, then without the track
//    count, when the line is too long); a session the station stopped
//    following keeps its tracks, with "session S: not followed (station
//    stopped), last frame ..., 3 tracks" and no STALE, since its feed may
//    go on (shorter: the id without its owner, then "not followed, last
//    frame ...", then "not followed, 3 tracks");
//  - `messages`, the station's latest lines to the user.
// When the rows are too few, the track rows are cut first, with a last line
// "... and N more tracks", then the messages.
std::vector<std::string> TableLines(const TrackBoard& board, const std::map<std::string, SessionLiveness>& sessions,
                                    const std::vector<std::string>& messages, absl::Time now, TableScreen screen);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_TRACK_TABLE_H_
