# Three anisoparamd replicas behind nginx, one published port.
#
#   docker compose -f docker/compose.yaml up --build -d
#   curl -s --data-binary @examples/patch.obj -H 'Content-Type: model/obj' \
#        'http://localhost:8080/v1/parameterize?beta=30' | head -c 300
#   docker compose -f docker/compose.yaml down
#
# The replicas are three services with fixed addresses on their own network
# (172.29.80.11-13), and docker/nginx.conf lists those addresses, not names:
# nginx 1.22 (Debian 12) and 1.26 resolve an upstream's server names once, at
# start, and refuse to start when one does not resolve, which a stopped
# container's name does not. With addresses nginx starts and serves while any
# replica is down, and its upstream keeps least_conn, keepalive and failure
# counts shared by its workers (`zone`). Scale out by adding a service here
# with the next address and a server line there. If 172.29.80.0/24 is taken
# on your hosts, change it in both files. Only nginx publishes a port
# (ANISOPARAM_HTTP_PORT, default 8080); the replicas are reachable only on the
# compose network.
#
# Memory: each replica runs ANISOPARAM_WORKERS=2 jobs at a time. Measured
# peaks (anisoparamd, an OBJ body, a 256x256 grid; tests/bench/gen_mesh.c
# disks): 100k vertices 0.11 GB, 1M vertices 0.95 GB (beta 0) to 1.02 GB
# (beta 30 with a field); two 1M jobs at once 1.86 GB, and 1.91 GB of the
# container's cgroup under this very limit (podman, 2 CPUs, 3 GB: both 200, no
# OOM). The 3 GB limit holds two 1M-vertex jobs plus about 1 GB of bodies
# being received and the daemon's own few MB. anisoparamd --max-memory defaults to this limit (the cgroup's), so
# the daemon queues or refuses (503/413) what would not fit instead of being
# OOM-killed; raise the limit with the workers (about 1.1 GB per worker for
# 1M-vertex patches, the largest you expect: ANISOPARAM_MAX_VERTICES).
# CPUs: at most 2, what a small host has (a larger `cpus` fails to start
# there); 2 workers use them.

name: anisoparam

x-anisoparamd: &anisoparamd
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: anisoparam:latest
  restart: unless-stopped
  environment:
    ANISOPARAM_BIND: 0.0.0.0
    ANISOPARAM_PORT: "8080"
    ANISOPARAM_WORKERS: "2"
    ANISOPARAM_QUEUE: "64"
    ANISOPARAM_MAX_BODY: 256M
    ANISOPARAM_JOB_TIMEOUT: "300"
    ANISOPARAM_GRACE: "60"
    ANISOPARAM_LOG_FORMAT: json
  # SIGTERM drains: running and queued jobs finish and are answered, for up
  # to ANISOPARAM_GRACE seconds; docker waits that long plus a margin before
  # SIGKILL. Meanwhile nginx sends new requests to the other replicas.
  stop_signal: SIGTERM
  stop_grace_period: 70s
  expose:
    - "8080"
  deploy:
    resources:
      limits:
        cpus: "2"
        memory: 3g
  # The image's HEALTHCHECK applies (GET /livez on ANISOPARAM_BIND/PORT).

networks:
  anisoparam:
    ipam:
      config:
        - subnet: 172.29.80.0/24

services:
  anisoparamd-1:
    <<: *anisoparamd
    networks:
      anisoparam:
        ipv4_address: 172.29.80.11
  anisoparamd-2:
    <<: *anisoparamd
    networks:
      anisoparam:
        ipv4_address: 172.29.80.12
  anisoparamd-3:
    <<: *anisoparamd
    networks:
      anisoparam:
        ipv4_address: 172.29.80.13

  nginx:
    image: nginx:1.26
    # The prefix (-p) holds nginx's temp files (docker/nginx.conf uses
    # relative temp paths); /var/cache/nginx is writable in this image.
    command: ["nginx", "-p", "/var/cache/nginx/", "-c", "/etc/nginx/nginx.conf", "-g", "daemon off;"]
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    ports:
      - "${ANISOPARAM_HTTP_PORT:-8080}:8080"
    networks:
      anisoparam:
        ipv4_address: 172.29.80.10
    # Started after the replicas, but not held back by one that is down or
    # unhealthy: nginx leaves a replica it cannot reach out and sends the
    # requests to the others (docker/nginx.conf).
    depends_on:
      - anisoparamd-1
      - anisoparamd-2
      - anisoparamd-3
    restart: unless-stopped
