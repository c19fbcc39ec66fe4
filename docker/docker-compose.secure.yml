# DDS Security for the compose demo (docs/deploy.md "Containers" and "Security"): layered over
# docker-compose.yml, it mounts the credentials `bioforage certs` wrote (BIOFORAGE_CERTS, a host
# folder) read-only at /certs in every container and gives each service its own identity in
# them (--secure /certs --identity NAME). The image carries Cyclone's security plugins and their
# libraries (scripts/docker-image). scripts/compose-demo --secure runs it all; by hand:
#
#   bioforage certs runs/c1/certs --robots 4
#   BIOFORAGE_RESULTS=$PWD/runs/c1 BIOFORAGE_CERTS=$PWD/runs/c1/certs docker-compose \
#     -f docker/docker-compose.yml -f docker/docker-compose.secure.yml -p c1 up
version: "2.4"

x-certs: &certs
  volumes:
    - ${BIOFORAGE_CERTS:?set BIOFORAGE_CERTS to the folder bioforage certs wrote}:/certs:ro

services:
  world:
    <<: *certs
    command: [/bin/world, --config, /results/config.textproto, --domain, "${BIOFORAGE_DOMAIN:-0}",
              --secure, /certs, --identity, world]
  supervisor:
    <<: *certs
    command: [/bin/supervisor, --config, /results/config.textproto, --domain,
              "${BIOFORAGE_DOMAIN:-0}", --out, /results, --secure, /certs, --identity, supervisor]
  agent-0:
    <<: *certs
    command: [/bin/agent, --config, /results/config.textproto, --domain, "${BIOFORAGE_DOMAIN:-0}",
              --id, "0", --secure, /certs, --identity, agent-0]
  agent-1:
    <<: *certs
    command: [/bin/agent, --config, /results/config.textproto, --domain, "${BIOFORAGE_DOMAIN:-0}",
              --id, "1", --secure, /certs, --identity, agent-1]
  agent-2:
    <<: *certs
    command: [/bin/agent, --config, /results/config.textproto, --domain, "${BIOFORAGE_DOMAIN:-0}",
              --id, "2", --secure, /certs, --identity, agent-2]
  agent-3:
    <<: *certs
    command: [/bin/agent, --config, /results/config.textproto, --domain, "${BIOFORAGE_DOMAIN:-0}",
              --id, "3", --secure, /certs, --identity, agent-3]
