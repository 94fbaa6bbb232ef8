# The server, and (profile "demo") a run of a recorded log through it:
#   docker-compose -f deploy/docker-compose.yml build       # both images (deploy/Dockerfile)
#   docker-compose -f deploy/docker-compose.yml up          # the server alone, on port 50051
#   docker-compose -f deploy/docker-compose.yml --profile demo up --exit-code-from demo
# The demo (deploy/demo.sh in the clients image) creates a session, starts a
# ground station on it, replays ./data/log (a uavtrack log directory, a
# Mid-360 or ROS recording; uavtrack_simulate --out deploy/data/log makes
# one) at the recorded pace, closes the session, waits for the ground
# station to write its files to the "shared" volume (tracks.csv, map.svg,
# replay_tracks.csv), prints what each program reports and, last, the
# server's Prometheus metrics (GET /metrics on port 9464), and exits: `up`
# then stops the server and returns the demo's exit code (0).
# Written for the Compose Specification, which Debian's docker-compose 1.29
# reads when the file has no version key and docker compose v2 always
# reads: no top-level name (1.29 refuses it), profiles, depends_on
# conditions. tests/deploy/compose_config_test.sh validates it with 1.29.

services:
  server:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
      target: server
    image: uavtrack:latest
    environment:
      UAVTRACK_ADDRESS: "0.0.0.0:50051"
      # The name the other containers dial: what session ids name as owner.
      UAVTRACK_ADVERTISE_ADDRESS: "server:50051"
      UAVTRACK_MAX_SESSIONS: "16"
      UAVTRACK_IDLE_TIMEOUT: "10m"
      UAVTRACK_SHUTDOWN_GRACE: "5s"
      # GET /metrics (Prometheus text, plain HTTP): the demo prints it at
      # its end; published on the host's loopback only.
      UAVTRACK_METRICS_ADDRESS: "0.0.0.0:9464"
    ports:
      - "50051:50051"
      - "127.0.0.1:9464:9464"
    read_only: true
    cap_drop:
      - ALL
    # The image's HEALTHCHECK, restated so that the timing is visible here:
    # grpc.health.v1 Check at UAVTRACK_ADDRESS's port, SERVING or unhealthy.
    healthcheck:
      test:
        - CMD
        - /opt/uavtrack/deploy/health_check.sh
        - --timeout
        - 2s
      interval: 10s
      timeout: 3s
      retries: 3
      start_period: 5s
    # Longer than the server's drain (twice UAVTRACK_SHUTDOWN_GRACE).
    stop_grace_period: 15s

  # One run of ./data/log through the server; ends by itself.
  demo:
    profiles:
      - demo
    build:
      context: ..
      dockerfile: deploy/Dockerfile
      target: clients
    image: uavtrack-clients:latest
    depends_on:
      server:
        condition: service_healthy
    entrypoint:
      - /opt/uavtrack/deploy/demo.sh
    command:
      - server:50051
      - /data/log
      - /shared
      - B_s
    environment:
      # The server's UAVTRACK_METRICS_ADDRESS, by its compose name.
      UAVTRACK_SERVER_METRICS: "server:9464"
    # The clients image's /shared belongs to uid 10001, and a named volume
    # mounted there for the first time takes that owner: the demo (uid
    # 10001) can write. A bind mount instead must be writable by 10001.
    volumes:
      - ./data:/data:ro
      - shared:/shared

volumes:
  shared:
