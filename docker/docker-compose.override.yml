# The viewer's page published on this machine: http://127.0.0.1:8080/ (PURSUIT_VIEW_PORT chooses another
# port; "0.0.0.0:..." instead of "127.0.0.1:..." would share it with other machines).
#
# docker-compose reads this file after docker-compose.yml by itself when no -f is given, so a plain
# `docker-compose up` publishes the page. Name it with any other -f files:
#   docker-compose -f docker-compose.yml -f docker-compose.override.yml -f docker-compose.mixed.yml up
# Not with docker-compose.host.yml: host networking takes no published ports (the viewer's page is then on
# the host's own port), which is why the port is not in docker-compose.yml itself.
version: "2.4"

services:
  viewer:
    ports: ["127.0.0.1:${PURSUIT_VIEW_PORT:-8080}:8080"]
