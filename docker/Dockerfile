# pursuit in a container: one image per DDS vendor, every subcommand through ENTRYPOINT ["pursuit"].
#
#   docker build -f docker/Dockerfile -t pursuit:fastdds .                                  # from the repo root
#   docker build -f docker/Dockerfile --build-arg PURSUIT_DDS=cyclonedds -t pursuit:cyclonedds .
#   docker run --rm pursuit:fastdds --version
#
# The build context is the repository root (docker/docker-compose.yml uses `context: ..`). The image holds
# /usr/local/bin/pursuit, /opt/pursuit/config and /opt/pursuit/scenarios; it runs as the user `pursuit` in
# /data, the one writable folder (mount a volume there for results).
ARG PURSUIT_DDS=fastdds

# ---- build: the `pursuit` executable only -------------------------------------------------------------
FROM debian:bookworm AS build
ARG PURSUIT_DDS
# The tests and the benchmarks are not built here (PURSUIT_BUILD_TESTS/BENCH=OFF below), so neither GoogleTest,
# Google Benchmark nor the tests/ and bench/ folders are needed. OpenSSL checks the --secure files (dds/);
# Boost (Beast, header-only) serves the view's page and ncurses draws its terminal (view/). fastddsgen is a Java program: the JRE comes
# through its dependencies, default-jre-headless is named so that it does not depend on them.
RUN set -eux; \
    case "$PURSUIT_DDS" in \
      fastdds)    vendor="libfastrtps-dev fastddsgen default-jre-headless" ;; \
      cyclonedds) vendor="cyclonedds-dev cyclonedds-tools" ;; \
      *) echo "PURSUIT_DDS='$PURSUIT_DDS': choose fastdds or cyclonedds" >&2; exit 1 ;; \
    esac; \
    apt-get update; \
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      cmake g++ make libeigen3-dev libspdlog-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libssl-dev \
      libboost-dev libncurses-dev $vendor; \
    rm -rf /var/lib/apt/lists/*

WORKDIR /src
# Exactly what the build of `pursuit` reads: the root CMakeLists.txt, its module folder cmake/, the IDL
# (dds/ generates the wire types from ${PROJECT_SOURCE_DIR}/idl) and every folder the root CMakeLists.txt
# adds with add_subdirectory() outside the tests/bench options. tests/docker/check_docker.sh checks this list.
COPY CMakeLists.txt ./
COPY cmake/ cmake/
COPY idl/ idl/
COPY core/ core/
COPY world/ world/
COPY protocol/ protocol/
COPY coordinator/ coordinator/
COPY agents/ agents/
COPY dds/ dds/
COPY runtime/ runtime/
COPY view/ view/
COPY cli/ cli/
# Named by the install rules (cmake/PursuitInstall.cmake), which this build does not run (the runtime stage
# copies them from the context); copied so that the build stage holds every folder the CMake files name.
COPY scenarios/ scenarios/
COPY config/ config/
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPURSUIT_DDS="$PURSUIT_DDS" \
      -DPURSUIT_BUILD_TESTS=OFF -DPURSUIT_FUZZ=OFF -DPURSUIT_BUILD_BENCH=OFF \
 && cmake --build build --target pursuit -j "$(nproc)" \
 && strip build/cli/pursuit \
 && build/cli/pursuit --version

# ---- runtime: the executable, the shared libraries it loads, the scenarios and DDS profiles ------------
FROM debian:bookworm-slim AS runtime
ARG PURSUIT_DDS
# The packages of the libraries `ldd pursuit` lists (dpkg -S), per vendor; apt brings their own dependencies
# (Fast DDS: foonathan-memory, tinyxml2, sqlite3, OpenSSL; Cyclone DDS: iceoryx, OpenSSL). libstdc++6,
# libgcc-s1 and libc6 are in the base image.
RUN set -eux; \
    case "$PURSUIT_DDS" in \
      fastdds)    vendor="libfastrtps2.9 libfastcdr1" ;; \
      cyclonedds) vendor="libddsc0debian" ;; \
      *) echo "PURSUIT_DDS='$PURSUIT_DDS': choose fastdds or cyclonedds" >&2; exit 1 ;; \
    esac; \
    apt-get update; \
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libspdlog1.10 libfmt9 libyaml-cpp0.7 libncursesw6 $vendor; \
    apt-get clean; \
    rm -rf /var/lib/apt/lists/*; \
    groupadd --system pursuit; \
    useradd --system --gid pursuit --home-dir /data --shell /usr/sbin/nologin pursuit; \
    mkdir -p /data /opt/pursuit; \
    chown pursuit:pursuit /data

COPY --from=build /src/build/cli/pursuit /usr/local/bin/pursuit
COPY config/ /opt/pursuit/config/
COPY scenarios/ /opt/pursuit/scenarios/
# Fails the build when a shared library is missing rather than at the first `docker run`.
RUN if ldd /usr/local/bin/pursuit | grep 'not found'; then exit 1; fi; pursuit --version

# The project's version (the root CMakeLists.txt's project(VERSION)); declared here, after the apt step, so
# that a new version does not invalidate its cache.
ARG PURSUIT_VERSION=unknown
LABEL org.opencontainers.image.title="pursuit" \
      org.opencontainers.image.description="Decentralized multi-agent pursuit-evasion over DDS (${PURSUIT_DDS})" \
      org.opencontainers.image.version="${PURSUIT_VERSION}" \
      io.pursuit.dds="${PURSUIT_DDS}"
ENV PURSUIT_DDS=${PURSUIT_DDS}
# No HEALTHCHECK here: the image runs every subcommand (sim, solve, world, agent, view), and "healthy" means
# something only for a world's run: docker/docker-compose.yml checks that the world's trace grows. An agent
# or a viewer ends on its own with a status that says why (`pursuit agent --help`), which restart policies use.
USER pursuit
WORKDIR /data
ENTRYPOINT ["pursuit"]
CMD ["--help"]
