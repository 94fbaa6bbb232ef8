# The uavtrack image: uavtrack_server, uavtrack_health_check and the client
# programs on Debian 12, built from the repository with its own scripts.
#   docker build -f deploy/Dockerfile -t uavtrack:latest .
#   docker run --rm -p 50051:50051 uavtrack:latest
# deploy/README.md has the environment variables, TLS and the rest.

# --- build: the project's Debian packages (scripts/setup), a Release build ---
FROM debian:12 AS build
WORKDIR /src
# scripts/setup alone first: the package layer is rebuilt only when the
# package list changes, not on every source edit.
COPY scripts/setup scripts/setup
RUN scripts/setup && rm -rf /var/lib/apt/lists/*
COPY . .
# server/all and client/all: the server and every client program, whatever
# their names, without the tests, benchmarks and tools.
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DUAVTRACK_BUILD_TESTS=OFF -DUAVTRACK_BUILD_BENCHMARKS=OFF \
 && cmake --build /build --target server/all client/all
RUN install -D -m 0755 /build/server/uavtrack_server /opt/uavtrack/bin/uavtrack_server \
 && install -D -m 0755 /build/client/uavtrack_health_check /opt/uavtrack/bin/uavtrack_health_check \
 && install -D -m 0755 deploy/entrypoint.sh /opt/uavtrack/deploy/entrypoint.sh \
 && find /build/client -maxdepth 1 -type f -perm -u+x -name 'uavtrack_*' -exec install -m 0755 {} /opt/uavtrack/bin/ \;

# --- runtime: the shared libraries the binaries link, nothing else ---
FROM debian:12-slim
# Found on the build stage's binaries with
#   ldd /opt/uavtrack/bin/* | awk '/=>/ {print $3}' | sort -u | xargs dpkg -S | cut -d: -f1 | sort -u
# (libc6, libgcc-s1, libstdc++6 and zlib1g are already in debian:12-slim;
# apt brings each package's own dependencies: librosbag-storage4d brings
# the ROS 1 libraries it loads). libpcap0.8 is for the Livox bridge's
# captures; librosbag-storage4d, libsqlite3-0, libzstd1 and liblz4-1 for the
# replay's ROS bags and MCAP files; libcpp-httplib0.11 for the ground
# station's web map (--http). The RUN after COPY fails the build if a
# library is still missing.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libabsl20220623 \
      libc-ares2 \
      libcpp-httplib0.11 \
      libgomp1 \
      libgrpc++1.51 \
      libgrpc29 \
      liblz4-1 \
      libpcap0.8 \
      libpcl-common1.13 \
      libpcl-filters1.13 \
      libpcl-kdtree1.13 \
      libpcl-octree1.13 \
      libpcl-sample-consensus1.13 \
      libpcl-search1.13 \
      libprotobuf32 \
      libre2-9 \
      librosbag-storage4d \
      libsqlite3-0 \
      libssl3 \
      libzstd1 \
 && rm -rf /var/lib/apt/lists/*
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
# The standard gRPC health service: SERVING, or unhealthy (also from the
# first moment of a shutdown).
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["/opt/uavtrack/bin/uavtrack_health_check", "--address", "127.0.0.1:50051"]
# The entrypoint execs the server, which drains on SIGTERM and exits 0.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/opt/uavtrack/deploy/entrypoint.sh"]
