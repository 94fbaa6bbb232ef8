#!/bin/sh
# Entrypoint of the uavtrack image: turns UAVTRACK_* environment variables
# into uavtrack_server flags and execs the server, so that it is PID 1 and
# gets the SIGTERM of `docker stop` / Kubernetes itself (a shell in between
# would swallow it and the server would be killed without its graceful
# shutdown). Arguments given to the container come after the mapped flags
# and therefore win over them (abseil flags: the last one counts).
#
#   UAVTRACK_SERVER_BIN        the server binary (default /opt/uavtrack/bin/uavtrack_server;
#                              the tests point it at the build tree's)
#   UAVTRACK_ADDRESS           --address, default 0.0.0.0:50051 (every interface: in a
#                              container, loopback would be unreachable from outside)
#   UAVTRACK_MAX_SESSIONS      --max_sessions
#   UAVTRACK_MAX_SUBSCRIBERS_PER_SESSION  --max_subscribers_per_session
#   UAVTRACK_MAX_POINTS_PER_SCAN          --max_points_per_scan
#   UAVTRACK_MAX_MESSAGE_BYTES            --max_message_bytes
#   UAVTRACK_IDLE_TIMEOUT      --idle_timeout (30s, 10m, inf)
#   UAVTRACK_SHUTDOWN_GRACE    --shutdown_grace; keep it below the engine's stop timeout
#                              (docker: 10 s, Kubernetes: terminationGracePeriodSeconds)
#   UAVTRACK_TLS_CERT, UAVTRACK_TLS_KEY   --tls_cert, --tls_key (PEM files, e.g. a mounted secret)
#   UAVTRACK_TLS_CLIENT_CA     --tls_client_ca (mutual TLS)
#   UAVTRACK_STATE_DIR         --state_dir: a writable directory (a mounted volume) where the
#                              sessions are kept, so that a restarted server serves them again
#   UAVTRACK_METRICS_ADDRESS   --metrics_address: host:port of GET /metrics (Prometheus text,
#                              plain HTTP); unset, no metrics endpoint
#   UAVTRACK_ADVERTISE_ADDRESS left in the environment, where the server reads it: the
#                              host:port clients are sent to for this replica's sessions
#
# An unset or empty variable leaves the server's default. Variables are
# never split or globbed, so a path with spaces stays one argument.
set -eu

bin=${UAVTRACK_SERVER_BIN:-/opt/uavtrack/bin/uavtrack_server}
if [ ! -x "$bin" ]; then
  echo "entrypoint: UAVTRACK_SERVER_BIN=$bin is not an executable file" >&2
  exit 127
fi

# POSIX sh has no arrays: each set variable's flag is put in front of "$@".
# The names are this script's own literals, so the eval only reads a
# variable; its value is never evaluated.
for pair in \
    max_sessions:UAVTRACK_MAX_SESSIONS \
    max_subscribers_per_session:UAVTRACK_MAX_SUBSCRIBERS_PER_SESSION \
    max_points_per_scan:UAVTRACK_MAX_POINTS_PER_SCAN \
    max_message_bytes:UAVTRACK_MAX_MESSAGE_BYTES \
    idle_timeout:UAVTRACK_IDLE_TIMEOUT \
    shutdown_grace:UAVTRACK_SHUTDOWN_GRACE \
    tls_cert:UAVTRACK_TLS_CERT \
    tls_key:UAVTRACK_TLS_KEY \
    tls_client_ca:UAVTRACK_TLS_CLIENT_CA \
    state_dir:UAVTRACK_STATE_DIR \
    metrics_address:UAVTRACK_METRICS_ADDRESS; do
  eval "value=\${${pair#*:}:-}"
  [ -z "$value" ] || set -- "--${pair%%:*}=$value" "$@"
done
set -- "--address=${UAVTRACK_ADDRESS:-0.0.0.0:50051}" "$@"

exec "$bin" "$@"
