# Three anisoparamd replicas behind nginx, one published port.
#
#   docker compose -f docker/compose.yaml up --build -d
#   curl -s --data-binary @examples/patch.obj -H 'Content-Type: model/obj' \
#        'http://localhost:8080/v1/parameterize?beta=30' | head -c 300
#   docker compose -f docker/compose.yaml down
#
# The replicas are three named services (not deploy.replicas) so that
# docker/nginx.conf can list them by name; scale out by adding a service here
# and a server line there. Only nginx publishes a port (ANISOPARAM_HTTP_PORT,
# default 8080); the replicas are reachable only on the compose network.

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
  # The image's HEALTHCHECK (GET /livez) applies; nginx waits for it below.

services:
  anisoparamd-1: *anisoparamd
  anisoparamd-2: *anisoparamd
  anisoparamd-3: *anisoparamd

  nginx:
    image: nginx:1.26
    # The prefix (-p) holds nginx's temp files (docker/nginx.conf uses
    # relative temp paths); /var/cache/nginx is writable in this image.
    command: ["nginx", "-p", "/var/cache/nginx/", "-c", "/etc/nginx/nginx.conf", "-g", "daemon off;"]
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    ports:
      - "${ANISOPARAM_HTTP_PORT:-8080}:8080"
    depends_on:
      anisoparamd-1:
        condition: service_healthy
      anisoparamd-2:
        condition: service_healthy
      anisoparamd-3:
        condition: service_healthy
    restart: unless-stopped
