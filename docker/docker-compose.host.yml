# Override: every container in the host's network namespace instead of the bridge network.
#
#   cd docker
#   docker-compose -f docker-compose.yml -f docker-compose.host.yml up --build
#   PURSUIT_DDS=cyclonedds docker-compose -f docker-compose.yml -f docker-compose.host.yml up --build
#
# Why a profile: with host networking all containers have the host's hostname and addresses, so Fast DDS
# (its host id is a hash of both) takes them for processes of one host and talks to them over its
# shared-memory transport — but each container has its own /dev/shm, so those segments reach nobody and
# the run silently hears nothing. The commands below therefore pass the vendor's UDP-only profile,
# /opt/pursuit/config/<vendor>/udp-only.xml: for Fast DDS, UDPv4 without the SHM transport; for Cyclone DDS
# (which uses shared memory only when a config enables it) a config that keeps it off. The directory follows
# PURSUIT_DDS, the variable that also picks the image, so the Fast DDS image never reads a Cyclone file or
# the other way round.
# Not `ipc: host` (which would make the SHM transport work): it puts every container into the host's IPC
# namespace and /dev/shm, where segments of killed agents (restart: on-failure) pile up and Fast DDS's
# per-domain port segments are shared with whatever else runs there under other users.
#
# The DDS traffic of domain 0 then goes out on the host's interfaces: pick another --domain when other DDS
# programs run on the same LAN.
#
# Compose does not merge `command` lists, so each one is restated; keep them in step with docker-compose.yml.
# The base file attaches the services to its default network only implicitly, which `network_mode` replaces
# (explicit `networks:` in the base file could not be removed here).
version: "2.4"

services:
  world:
    network_mode: host
    command: ["--log-level", "info", "world", "--scenario", "/opt/pursuit/scenarios/paper.yaml",
              "--episodes", "${PURSUIT_EPISODES:-40}", "--domain", "0", "--out", "/data/results",
              "--startup-ms", "${PURSUIT_STARTUP_MS:-120000}", "--min-tick-ms", "${PURSUIT_MIN_TICK_MS:-0}",
              "--dds-profile", "/opt/pursuit/config/${PURSUIT_DDS:-fastdds}/udp-only.xml"]

  pursuer:
    network_mode: host
    command: ["--log-level", "info", "agent", "--role", "pursuer", "--id", "auto", "--scenario", "/opt/pursuit/scenarios/paper.yaml",
              "--domain", "0", "--dds-profile", "/opt/pursuit/config/${PURSUIT_DDS:-fastdds}/udp-only.xml"]

  evader:
    network_mode: host
    command: ["--log-level", "info", "agent", "--role", "evader", "--id", "auto", "--scenario", "/opt/pursuit/scenarios/paper.yaml",
              "--domain", "0", "--dds-profile", "/opt/pursuit/config/${PURSUIT_DDS:-fastdds}/udp-only.xml"]

  viewer:
    network_mode: host
    # On the host's network the page is at 127.0.0.1:PURSUIT_VIEW_PORT itself (the base file's `ports` do
    # not apply to host networking).
    command: ["view", "--domain", "0", "--lines", "--serve", "127.0.0.1:${PURSUIT_VIEW_PORT:-8080}",
              "--dds-profile", "/opt/pursuit/config/${PURSUIT_DDS:-fastdds}/udp-only.xml"]
