# The bioforage demo in containers: the world, the supervisor and four agents, each in its own
# container of the image that scripts/docker-image builds FROM scratch, on a compose network
# with no way out (internal: true). DDS finds the peers by service name (docker/cyclonedds.xml,
# CYCLONEDDS_URI set by the image). The run's folder is a bind mount: BIOFORAGE_RESULTS (a host
# folder holding config.textproto) is /results in every container; the supervisor writes
# events.csv, run.pb and summary.json there. scripts/compose-demo runs it all; by hand:
#
#   BIOFORAGE_RESULTS=$PWD/runs/c1 docker-compose -f docker/docker-compose.yml -p c1 up
#
# Debian's docker-compose 1.29 runs it (file format 2.4).
version: "2.4"

x-node: &node
  image: ${BIOFORAGE_IMAGE:-bioforage:local}
  networks: [dds]
  volumes:
    - ${BIOFORAGE_RESULTS:?set BIOFORAGE_RESULTS to the run folder}:/results
  init: false
  restart: "no"

services:
  world:
    <<: *node
    hostname: world
    command: [/bin/world, --config, /results/config.textproto, --domain, "${BIOFORAGE_DOMAIN:-0}"]
  supervisor:
    <<: *node
    hostname: supervisor
    depends_on: [world]
    command: [/bin/supervisor, --config, /results/config.textproto, --domain,
              "${BIOFORAGE_DOMAIN:-0}", --out, /results]
  agent-0:
    <<: *node
    hostname: agent-0
    depends_on: [world, supervisor]
    command: [/bin/agent, --config, /results/config.textproto, --domain, "${BIOFORAGE_DOMAIN:-0}",
              --id, "0"]
  agent-1:
    <<: *node
    hostname: agent-1
    depends_on: [world, supervisor]
    command: [/bin/agent, --config, /results/config.textproto, --domain, "${BIOFORAGE_DOMAIN:-0}",
              --id, "1"]
  agent-2:
    <<: *node
    hostname: agent-2
    depends_on: [world, supervisor]
    command: [/bin/agent, --config, /results/config.textproto, --domain, "${BIOFORAGE_DOMAIN:-0}",
              --id, "2"]
  agent-3:
    <<: *node
    hostname: agent-3
    depends_on: [world, supervisor]
    command: [/bin/agent, --config, /results/config.textproto, --domain, "${BIOFORAGE_DOMAIN:-0}",
              --id, "3"]

networks:
  dds:
    internal: true
