# The paper experiment in containers: one world, 10 pursuers, 2 evaders and a viewer, each its own container
# and DDS participant on domain 0.
#
#   cd docker
#   docker-compose up --build                               # Fast DDS image (pursuit:fastdds)
#   PURSUIT_DDS=cyclonedds docker-compose up --build        # Cyclone DDS image (pursuit:cyclonedds)
#   docker-compose up --exit-code-from world                # stop everything when the world is done
#
# The world's flags from the environment: PURSUIT_EPISODES (default 40), PURSUIT_STARTUP_MS (how long it
# waits for every agent before it refuses the run; 120000) and PURSUIT_MIN_TICK_MS (its pace; 0).
#
# The results (results.json, trace.jsonl) go to the named volume `results`, mounted at /data:
#   docker cp "$(docker-compose ps -q world)":/data/results ./out
# A bind mount (`./out:/data`) works too, but the containers run as the non-root user `pursuit`, so the
# host folder must exist and be writable for that user first.
#
# Format 2.4, `scale:` per service: plain `docker-compose up` starts 10 pursuers and 2 evaders, and
# `docker-compose up --scale pursuer=N` overrides it. The agents claim a free id of their role over DDS
# (`--id auto`), so the replicas need no per-container id. The world waits for as many agents as the
# scenario lists (paper.yaml: 10 pursuers, 2 evaders); tests/docker/check_docker.sh checks the scales
# against it.
#
# Discovery: the default network below is a user-defined bridge network. A Linux bridge forwards multicast
# between its ports, so both vendors' default SPDP multicast discovery works across the containers and no
# DDS profile is needed. Fast DDS's shared-memory transport stays out of the way here: each container has
# its own hostname and address, so Fast DDS sees the others as remote hosts and uses UDP (compare the host
# override). Every DDS setting stays a flag of the command (world/agent/launch/view accept
# --dds-profile FILE, --peers HOST[,HOST], --interface NAME|ADDRESS, --discovery-server HOST:PORT), e.g.
# for a network without multicast:  --peers world  (the compose service names resolve on this network).
# For host networking use the override: docker-compose -f docker-compose.yml -f docker-compose.host.yml up
version: "2.4"

# Every service: the same image, built from docker/Dockerfile (the build cache makes the 2nd..4th build free;
# with `build:` on each, `up SERVICE` or `--no-deps` never tries to pull a `pursuit` image from a registry).
x-pursuit: &pursuit
  build:
    context: ..
    dockerfile: docker/Dockerfile
    args:
      PURSUIT_DDS: ${PURSUIT_DDS:-fastdds}
  image: pursuit:${PURSUIT_DDS:-fastdds}

services:
  world:
    <<: *pursuit
    command: ["--log-level", "info", "world", "--scenario", "/opt/pursuit/scenarios/paper.yaml",
              "--episodes", "${PURSUIT_EPISODES:-40}", "--domain", "0", "--out", "/data/results",
              "--startup-ms", "${PURSUIT_STARTUP_MS:-120000}", "--min-tick-ms", "${PURSUIT_MIN_TICK_MS:-0}"]
    volumes:
      - results:/data
    # Healthy while the run makes progress: the trace (trace.jsonl.tmp until the run ends) gains a line per
    # tick, through a buffer: every few ticks. Unhealthy when no tick has been written for 30 s after the
    # start period, which covers the world's wait for its agents (PURSUIT_STARTUP_MS: the run is refused
    # at its end anyway).
    healthcheck:
      test: ["CMD-SHELL", "test $$(( $$(date +%s) - $$(stat -c %Y /data/results/trace.jsonl.tmp 2>/dev/null || echo 0) )) -lt 30"]
      interval: 5s
      timeout: 3s
      retries: 3
      start_period: 120s

  pursuer:
    <<: *pursuit
    command: ["--log-level", "info", "agent", "--role", "pursuer", "--id", "auto", "--scenario", "/opt/pursuit/scenarios/paper.yaml",
              "--domain", "0"]
    scale: 10
    depends_on: [world]
    # A container whose process dies (a crash, the OOM killer, exit 1: its id collided with another
    # agent's; 3: no world) is started again; its agent takes a free id and joins at the next episode.
    # 2 (bad arguments, a scenario that differs from the world's) is not worth it, but on-failure cannot
    # tell them apart, hence the bound. `docker kill` and `docker stop` are manual stops: Docker does not
    # restart those. After the world refused the run its agents exit 1 and are restarted in vain: run a
    # finite experiment with `docker-compose up --exit-code-from world`, which stops them with the world.
    restart: on-failure:5

  evader:
    <<: *pursuit
    command: ["--log-level", "info", "agent", "--role", "evader", "--id", "auto", "--scenario", "/opt/pursuit/scenarios/paper.yaml",
              "--domain", "0"]
    scale: 2
    depends_on: [world]
    restart: on-failure:5

  # The live view: its lines in `docker-compose logs viewer`, its page on port 8080 of its container,
  # published on the engine's machine at http://127.0.0.1:8080/ by docker-compose.override.yml (which a
  # plain `docker-compose up` reads too). It stays up after the run, for the page, and follows the next run
  # on the domain; `docker-compose up --exit-code-from world` stops it with the world.
  viewer:
    <<: *pursuit
    command: ["view", "--domain", "0", "--lines", "--serve", "0.0.0.0:8080"]
    depends_on: [world]

networks:
  default:
    driver: bridge

volumes:
  results:
