#!/usr/bin/env bash
# deploy/demo.sh (the compose demo) with the build tree's programs against
# a real server on an ephemeral loopback port (its metrics on another): it
# must end by itself with exit 0 after the ground station wrote its files,
# the ground station having received exactly the replay's tracks, and
# print the server's metrics last, which Debian's prometheus-client parser
# reads back with the replayed scans counted (demo_metrics_check.py); exit
# 1 when the metrics address is not one (the gRPC port), and without a log.
#   demo_test.sh SERVER_BIN CLIENT_BIN_DIR SIMULATE_BIN
set -euo pipefail
server_bin=$1 client_dir=$2 simulate=$3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
work=$(mktemp -d)
server_pid=""
cleanup() {
  [ -z "$server_pid" ] || kill -TERM "$server_pid" 2>/dev/null || true
  [ -z "$server_pid" ] || wait "$server_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

"$simulate" --scenario sc4-moderate --scans 30 --out "$work/log" >/dev/null
mkfifo "$work/server.out"
"$server_bin" --address 127.0.0.1:0 --metrics_address 127.0.0.1:0 --shutdown_grace 1s \
  >"$work/server.out" 2>"$work/server.err" &
server_pid=$!
exec 3<"$work/server.out"
read -r line <&3 || { echo "FAIL: the server printed nothing"; cat "$work/server.err"; exit 1; }
port=$(sed -n 's/^listening on port \([0-9]*\).*/\1/p' <<<"$line")
[ -n "$port" ] || { echo "FAIL: not a port line: $line"; exit 1; }
read -r line <&3 || { echo "FAIL: the server printed no metrics line"; cat "$work/server.err"; exit 1; }
metrics=$(sed -n 's|^metrics at http://\(.*\)/metrics$|\1|p' <<<"$line")
[ -n "$metrics" ] || { echo "FAIL: not a metrics line: $line"; exit 1; }
cat <&3 >/dev/null &

mkdir "$work/out"
status=0
UAVTRACK_CLIENT_BIN_DIR=$client_dir UAVTRACK_REPLAY_SPEED=0 UAVTRACK_SERVER_METRICS=$metrics \
  "$here/../../deploy/demo.sh" "127.0.0.1:$port" "$work/log" "$work/out" >"$work/demo.txt" 2>&1 || status=$?
cat "$work/demo.txt"
[ "$status" -eq 0 ] || { echo "FAIL: demo.sh exited $status"; exit 1; }
for expected in "replayed 30 scans to session " "closed session " \
                "the ground station received exactly the tracks the replay got back"; do
  grep -qF "$expected" "$work/demo.txt" || { echo "FAIL: no '$expected' in its output"; exit 1; }
done
for file in tracks.csv map.svg replay_tracks.csv ticket metrics.txt; do
  [ -s "$work/out/$file" ] || { echo "FAIL: demo.sh wrote no $file"; exit 1; }
done
/usr/bin/python3 "$here/demo_metrics_check.py" "$work/demo.txt" 30 || exit 1

# The gRPC port answers a GET with HTTP/2 frames, which wget takes for an
# HTTP/0.9 reply: demo.sh must see that it is no metrics.
mkdir "$work/out2"
status=0
UAVTRACK_CLIENT_BIN_DIR=$client_dir UAVTRACK_REPLAY_SPEED=0 UAVTRACK_SERVER_METRICS=127.0.0.1:$port \
  "$here/../../deploy/demo.sh" "127.0.0.1:$port" "$work/log" "$work/out2" >"$work/demo2.txt" 2>&1 || status=$?
[ "$status" -eq 1 ] && grep -qF "demo: no Prometheus text at http://127.0.0.1:$port/metrics" "$work/demo2.txt" &&
  ! grep -qF "demo: the server's metrics" "$work/demo2.txt" ||
  { echo "FAIL: metrics at the gRPC port: exit $status, $(cat "$work/demo2.txt")"; exit 1; }

status=0
UAVTRACK_CLIENT_BIN_DIR=$client_dir "$here/../../deploy/demo.sh" "127.0.0.1:$port" "$work/none" "$work/out" \
  2>"$work/err.txt" || status=$?
[ "$status" -eq 1 ] && grep -qF "demo: no log at $work/none" "$work/err.txt" ||
  { echo "FAIL: a missing log: exit $status, $(cat "$work/err.txt")"; exit 1; }
echo "ok: demo.sh ended by itself with the ground station's files and the server's metrics;" \
  "metrics that are not and a missing log are exit 1"
