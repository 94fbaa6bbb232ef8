#!/bin/sh
# The compose demo (deploy/docker-compose.yml, profile "demo"), in the
# clients image: what scripts/run does with the build tree, against the
# server container. Creates a session, starts a ground station on it and
# waits for its "subscribed to session" line (so that it misses no frame),
# replays the log, closes the session, and waits for the ground station,
# which ends when the session is closed, after writing its files. Prints
# each program's summary (the replay's scans, frames and track rows) and,
# with UAVTRACK_SERVER_METRICS, last of all the server's Prometheus metrics
# (also kept as OUT/metrics.txt). Exits 0 when every step succeeded, else
# with the first failure's code (1 when the metrics could not be fetched).
#
#   demo.sh SERVER LOG OUT [PRESET]
#     SERVER  host:port of uavtrack_server
#     LOG     what uavtrack_replay --log reads (a recorded log directory, ...)
#     OUT     writable directory: ticket, tracks.csv, map.svg, replay_tracks.csv
#     PRESET  detector preset of the session (default B_s)
#   UAVTRACK_REPLAY_SPEED    the replay's --speed (default 1, the recorded pace; 0: as fast
#                            as the server answers)
#   UAVTRACK_CLIENT_BIN_DIR  the programs' directory (default /opt/uavtrack/bin;
#                            the tests point it at the build tree's client/)
#   UAVTRACK_SERVER_METRICS  host:port of the server's --metrics_address: its GET /metrics
#                            (text format 0.0.4) is fetched with wget and printed at the end
set -eu

if [ $# -lt 3 ] || [ $# -gt 4 ]; then
  echo "usage: demo.sh SERVER LOG OUT [PRESET]" >&2
  exit 2
fi
server=$1 log=$2 out=$3 preset=${4:-B_s}
bin=${UAVTRACK_CLIENT_BIN_DIR:-/opt/uavtrack/bin}
if [ ! -e "$log" ]; then
  echo "demo: no log at $log (put a recorded log there; deploy/README.md, Compose)" >&2
  exit 1
fi

"$bin/uavtrack_session" --server "$server" --create "$out/ticket" --preset "$preset"

# The ground station's stdout comes through a FIFO, read until it says it
# is subscribed; the rest is copied to ours.
fifo_dir=$(mktemp -d)
trap 'rm -rf "$fifo_dir"' EXIT
mkfifo "$fifo_dir/station"
"$bin/uavtrack_ground_station" --server "$server" --ticket "$out/ticket" --table off \
  --csv "$out/tracks.csv" --svg "$out/map.svg" >"$fifo_dir/station" &
station=$!
exec 3<"$fifo_dir/station"
subscribed=""
while IFS= read -r line <&3; do
  echo "$line"
  case "$line" in "subscribed to session "*) subscribed=yes; break ;; esac
done
if [ -z "$subscribed" ]; then
  status=0
  wait "$station" || status=$?
  echo "demo: the ground station ended before subscribing (exit $status)" >&2
  exit 1
fi
cat <&3 &
copier=$!

status=0
"$bin/uavtrack_replay" --server "$server" --ticket "$out/ticket" --log "$log" --speed "${UAVTRACK_REPLAY_SPEED:-1}" \
  --tracks_out "$out/replay_tracks.csv" || status=$?
# Closed whatever the replay did: the ground station ends only then. If
# the close fails, SIGTERM ends it instead (it writes its files and exits).
close_status=0
"$bin/uavtrack_session" --server "$server" --close "$out/ticket" || close_status=$?
[ "$close_status" -eq 0 ] || kill -TERM "$station"
[ "$status" -ne 0 ] || status=$close_status
station_status=0
wait "$station" || station_status=$?
wait "$copier" || true
[ "$status" -ne 0 ] || status=$station_status
if [ "$status" -eq 0 ]; then
  if cmp -s "$out/replay_tracks.csv" "$out/tracks.csv"; then
    echo "the ground station received exactly the tracks the replay got back"
  else
    echo "the ground station's tracks differ from the replay's: compare replay_tracks.csv and tracks.csv"
  fi
fi
# After the close: the counters hold the whole run, and no session is open.
metrics=${UAVTRACK_SERVER_METRICS:-} fetched=""
if [ -n "$metrics" ]; then
  # wget takes any bytes without a status line as an HTTP/0.9 answer (a
  # gRPC port's HTTP/2 frames, say): the text must have the server's types.
  fetch_status=0
  wget --quiet --tries=1 --timeout=10 --output-document="$out/metrics.txt" "http://$metrics/metrics" ||
    fetch_status=$?
  if [ "$fetch_status" -eq 0 ] && grep -q '^# TYPE uavtrack_' "$out/metrics.txt"; then
    fetched=yes
  else
    echo "demo: no Prometheus text at http://$metrics/metrics (wget exit $fetch_status;" \
      "is it the server's --metrics_address?)" >&2
    [ "$status" -ne 0 ] || status=1
  fi
fi
if [ "$status" -eq 0 ]; then
  echo "demo: done; files in $out:"
  ls -l "$out"
fi
if [ -n "$fetched" ]; then
  echo "demo: the server's metrics (http://$metrics/metrics):"
  cat "$out/metrics.txt"
fi
exit "$status"
