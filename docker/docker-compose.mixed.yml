# Override: the mixed-vendor run in containers. The world runs the other vendor's image, the agents and the
# viewer PURSUIT_DDS's: a Cyclone DDS world with Fast DDS agents by default.
#
#   cd docker
#   docker-compose -f docker-compose.yml -f docker-compose.override.yml -f docker-compose.mixed.yml up --build
#   PURSUIT_DDS=cyclonedds PURSUIT_WORLD_DDS=fastdds docker-compose -f docker-compose.yml \
#     -f docker-compose.override.yml -f docker-compose.mixed.yml up --build
# (docker-compose.override.yml publishes the viewer's page.)
#
# Both vendors discover each other by multicast on the bridge network and speak the same IDL (DESIGN §7's
# wire rules); the run gives the digests of a single-vendor one.
version: "2.4"

services:
  world:
    build:
      args:
        PURSUIT_DDS: ${PURSUIT_WORLD_DDS:-cyclonedds}
    image: pursuit:${PURSUIT_WORLD_DDS:-cyclonedds}
