# The server, a log replay feeding it and a ground station reading the
# tracks, each in its own container of the same image (deploy/Dockerfile):
#   docker compose -f deploy/docker-compose.yml up --build
# The replay creates the session and writes its ticket (id and token) to the
# shared volume; the ground station subscribes with that ticket. Put the
# recorded log in ./data/log (a uavtrack log directory, or PCD files with a
# TUM pose file). The tracks end up in the shared volume's tracks.csv.
name: uavtrack

services:
  server:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    image: uavtrack:latest
    environment:
      UAVTRACK_ADDRESS: "0.0.0.0:50051"
      # The name the other containers dial: what session ids name as owner.
      UAVTRACK_ADVERTISE_ADDRESS: "server:50051"
      UAVTRACK_MAX_SESSIONS: "16"
      UAVTRACK_IDLE_TIMEOUT: "10m"
      UAVTRACK_SHUTDOWN_GRACE: "5s"
    ports:
      - "50051:50051"
    # The image's HEALTHCHECK, restated so that the timing is visible here:
    # grpc.health.v1 Check, SERVING or unhealthy.
    healthcheck:
      test:
        - CMD
        - /opt/uavtrack/bin/uavtrack_health_check
        - --address
        - 127.0.0.1:50051
        - --timeout
        - 2s
      interval: 10s
      timeout: 3s
      retries: 3
      start_period: 5s
    # Longer than the server's drain (twice UAVTRACK_SHUTDOWN_GRACE).
    stop_grace_period: 15s

  # One-shot: creates the session and writes its ticket for the others.
  session:
    image: uavtrack:latest
    depends_on:
      server:
        condition: service_healthy
    entrypoint:
      - /opt/uavtrack/bin/uavtrack_session
    command:
      - --server
      - server:50051
      - --create
      - /shared/ticket
      - --preset
      - B_s
    volumes:
      - shared:/shared

  # Follows the session until it is closed; its files land in the volume.
  ground_station:
    image: uavtrack:latest
    depends_on:
      session:
        condition: service_completed_successfully
    entrypoint:
      - /opt/uavtrack/bin/uavtrack_ground_station
    command:
      - --server
      - server:50051
      - --ticket
      - /shared/ticket
      - --table
      - "off"
      - --csv
      - /shared/tracks.csv
      - --svg
      - /shared/map.svg
    volumes:
      - shared:/shared

  # Replays ./data/log (uavtrack_simulate --out deploy/data/log) at the
  # recorded pace. Compose cannot wait for the ground station's
  # "subscribed" line (scripts/run does), so a ground station that
  # subscribes a moment late starts with the latest frame.
  replay:
    image: uavtrack:latest
    depends_on:
      ground_station:
        condition: service_started
    entrypoint:
      - /opt/uavtrack/bin/uavtrack_replay
    command:
      - --server
      - server:50051
      - --ticket
      - /shared/ticket
      - --log
      - /data/log
      - --speed
      - "1"
      - --tracks_out
      - /shared/replay_tracks.csv
    volumes:
      - ./data:/data:ro
      - shared:/shared

volumes:
  shared:
