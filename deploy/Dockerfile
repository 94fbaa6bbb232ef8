# The uavtrack images, built from the repository with its own scripts:
#   docker build -f deploy/Dockerfile -t uavtrack:latest .                          # the server
#   docker build -f deploy/Dockerfile --target clients -t uavtrack-clients:latest .  # the clients
# The server image holds uavtrack_server and its health check only; the
# client programs (replay, session, ground station, Livox bridge) and the
# libraries they read recordings with are the clients image's.
# deploy/README.md has the environment variables, TLS, the sizes and the rest.

# --- build: the project's Debian packages (scripts/setup), a Release build ---
FROM debian:12 AS build
WORKDIR /src
# scripts/setup alone first: the package layer is rebuilt only when the
# package list changes, not on every source edit.
COPY scripts/setup scripts/setup
RUN scripts/setup && rm -rf /var/lib/apt/lists/*
COPY . .
# The service and its clients only (no tools, tests or benchmarks, so no
# PCL io and no VTK): server/all and client/all, whatever their names. One
# RUN that also removes the build tree: with the vfs storage driver every
# layer is a whole copy of the file system (scripts/container-test).
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DUAVTRACK_SERVICE_ONLY=ON \
 && cmake --build /build --target server/all client/all \
 && install -D -m 0755 /build/server/uavtrack_server /opt/uavtrack/bin/uavtrack_server \
 && install -D -m 0755 /build/client/uavtrack_health_check /opt/uavtrack/bin/uavtrack_health_check \
 && install -D -m 0755 deploy/entrypoint.sh /opt/uavtrack/deploy/entrypoint.sh \
 && install -D -m 0755 deploy/health_check.sh /opt/uavtrack/deploy/health_check.sh \
 && install -D -m 0755 deploy/demo.sh /opt/uavtrack-clients/deploy/demo.sh \
 && find /build/client -maxdepth 1 -type f -perm -u+x -name 'uavtrack_*' -exec install -D -t /opt/uavtrack-clients/bin {} + \
 && rm -rf /build

# --- clients: the client programs and the libraries they link ---
FROM debian:12-slim AS clients
# Found on the binaries with
#   ldd /opt/uavtrack/bin/* | awk '/=>/ {print $3}' | xargs readlink -f | xargs dpkg -S | cut -d: -f1 | sort -u
# (libc6, libgcc-s1, libstdc++6, zlib1g and liblz4-1 are in debian:12-slim;
# apt brings each package's own dependencies: librosbag-storage4d brings
# the ROS 1 libraries it loads). libpcap0.8 is for the Livox bridge's
# captures; librosbag-storage4d, libsqlite3-0 and libzstd1 for the replay's
# ROS bags and MCAP files; libcpp-httplib0.11 for the ground station's web
# map (--http). wget is demo.sh's fetch of the server's /metrics. The RUN
# after COPY fails the build if a library is missing.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libabsl20220623 \
      libc-ares2 \
      libcpp-httplib0.11 \
      libgrpc++1.51 \
      libgrpc29 \
      libpcap0.8 \
      libprotobuf32 \
      libre2-9 \
      librosbag-storage4d \
      libsqlite3-0 \
      libssl3 \
      libzstd1 \
      wget \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
RUN groupadd --system --gid 10001 uavtrack \
 && useradd --system --uid 10001 --gid uavtrack --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin uavtrack \
 && install -d -o 10001 -g 10001 -m 0755 /shared
COPY --from=build /opt/uavtrack-clients /opt/uavtrack
RUN ! ldd /opt/uavtrack/bin/* | grep 'not found' \
 && for program in /opt/uavtrack/bin/*; do "$program" --help >/dev/null || exit 1; done
# /shared belongs to 10001: a named volume mounted there for the first time
# takes the mount point's owner, so the clients can write their tickets and
# track files to it (deploy/docker-compose.yml).
USER 10001:10001
WORKDIR /shared
CMD ["/opt/uavtrack/bin/uavtrack_session", "--help"]

# --- server (the default target): uavtrack_server and its health check ---
FROM debian:12-slim AS server
# Found as for the clients. uavtrack_server links PCL's common and filters
# (the detector's VoxelGrid), whose packages bring search, kdtree, octree
# and sample-consensus; none of them needs VTK (tests/deploy/
# server_links_test.sh checks the binary loads none). libcpp-httplib0.11
# serves --metrics_address. liblz4-1 is in debian:12-slim.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libabsl20220623 \
      libc-ares2 \
      libcpp-httplib0.11 \
      libgomp1 \
      libgrpc++1.51 \
      libgrpc29 \
      libpcl-common1.13 \
      libpcl-filters1.13 \
      libprotobuf32 \
      libre2-9 \
      libssl3 \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
# A fixed numeric uid, so that Kubernetes' runAsNonRoot can check it and
# mounted secrets can be made readable to it alone.
RUN groupadd --system --gid 10001 uavtrack \
 && useradd --system --uid 10001 --gid uavtrack --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin uavtrack
COPY --from=build /opt/uavtrack /opt/uavtrack
RUN ! ldd /opt/uavtrack/bin/* | grep 'not found' \
 && /opt/uavtrack/bin/uavtrack_server --help >/dev/null
USER 10001:10001
EXPOSE 50051
ENV UAVTRACK_ADDRESS=0.0.0.0:50051
# The standard gRPC health service at the address the server listens on
# (UAVTRACK_ADDRESS, a wildcard host dialled on loopback): SERVING, or
# unhealthy (also from the first moment of a shutdown).
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["/opt/uavtrack/deploy/health_check.sh"]
# The entrypoint execs the server, which drains on SIGTERM and exits 0.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/opt/uavtrack/deploy/entrypoint.sh"]
