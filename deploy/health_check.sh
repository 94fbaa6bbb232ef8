#!/bin/sh
# The image's HEALTHCHECK: uavtrack_health_check against the address the
# server was told to listen on (UAVTRACK_ADDRESS, as entrypoint.sh passes
# it), so that a server moved to another port is still checked. A wildcard
# host (0.0.0.0, [::], empty) is dialled on loopback; any other host as
# given. Extra arguments go to uavtrack_health_check (e.g. --tls_ca ... for
# a server with TLS). Exit 0 when SERVING, 1 otherwise (its own codes).
#
#   UAVTRACK_ADDRESS            default 0.0.0.0:50051, as in entrypoint.sh
#   UAVTRACK_HEALTH_CHECK_BIN   default /opt/uavtrack/bin/uavtrack_health_check
#                               (the tests point it at the build tree's)
set -eu

bin=${UAVTRACK_HEALTH_CHECK_BIN:-/opt/uavtrack/bin/uavtrack_health_check}
address=${UAVTRACK_ADDRESS:-0.0.0.0:50051}
port=${address##*:}
host=${address%:*}
case "$port" in
  '' | *[!0-9]*)
    echo "health_check: UAVTRACK_ADDRESS=$address has no numeric port" >&2
    exit 1
    ;;
esac
[ "$host" != "$address" ] || host=""
case "$host" in
  '' | 0.0.0.0 | '*') host=127.0.0.1 ;;
  '[::]') host='[::1]' ;;
esac

exec "$bin" --address "$host:$port" "$@"
