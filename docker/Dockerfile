# anisoparam container image: anisoparamd (the HTTP service) and anisoparam (the CLI).
#
#   docker build -f docker/Dockerfile -t anisoparam .        (from the repository root)
#   docker run --rm -p 8080:8080 anisoparam
#
# Stage 1 builds with the same package script as the README and CI
# (scripts/install-deps.sh --build); stage 2 is debian:12-slim with only the
# shared libraries the two binaries load (checked with ldd on Debian 12).

# ---------------------------------------------------------------- build stage
FROM debian:12 AS build

WORKDIR /src
# The package script first, so that the package layer is cached across source edits.
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN sh scripts/install-deps.sh --build && rm -rf /var/lib/apt/lists/*

# The rest of the tree (.dockerignore keeps build/ and .git/ out).
COPY . .
RUN make -j"$(nproc)" BUILD=/src/build \
 && strip /src/build/anisoparamd /src/build/anisoparam

# -------------------------------------------------------------- runtime stage
FROM debian:12-slim

# Runtime libraries only (Debian 12 package names), every library
# `ldd build/anisoparamd` lists (the rest come with these or with the base):
#   libmicrohttpd12                          HTTP server (pulls libgnutls30)
#   libcjson1                                JSON
#   libcairo2                                the svg and png pictures (api/picture*.c;
#                                            pulls pixman, fontconfig, freetype, libpng)
#   zlib1g                                   gzip request/response bodies (api/gzip.c);
#                                            already in debian:12-slim, listed to be explicit
#   libcholmod3 libumfpack5 libklu1 libbtf1 libamd2 libcolamd2 libsuitesparseconfig5
#                                            SuiteSparse: sparse Cholesky and LU
#   libopenblas0-pthread                     BLAS/LAPACK behind them (provides libblas.so.3)
#   busybox                                  `busybox wget` for the HEALTHCHECK (0.8 MB; curl
#                                            would bring libcurl and a dozen libraries)
# The web viewer (GET /) and three.js are embedded in anisoparamd at build
# time (libjs-three is a build-stage package only), so nothing more here.
# The layer cleans up after itself (apt-get clean: the downloaded .debs in
# /var/cache/apt; the package lists): the official debian images do that with
# an apt hook, other bases do not, and the image must not depend on it.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
        libmicrohttpd12 libcjson1 libcairo2 zlib1g \
        libcholmod3 libumfpack5 libklu1 libbtf1 libamd2 libcolamd2 libsuitesparseconfig5 \
        libopenblas0-pthread \
        busybox \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin \
 && groupadd --gid 10001 anisoparam \
 && useradd --uid 10001 --gid 10001 --no-create-home --home-dir /nonexistent \
        --shell /usr/sbin/nologin anisoparam

COPY --from=build /src/build/anisoparamd /src/build/anisoparam /usr/local/bin/
COPY docker/healthcheck.sh /usr/local/bin/anisoparam-healthcheck
COPY examples/ /usr/share/anisoparam/examples/

# Inside a container the service must listen on every interface; the other
# settings keep the daemon's defaults (see `anisoparamd --help`) and can be
# set with ANISOPARAM_* variables at `docker run -e` time.
ENV ANISOPARAM_BIND=0.0.0.0 \
    ANISOPARAM_PORT=8080

# Huge pages for malloc (about twice as fast on large patches; see
# platform/process_tuning.c). Set here, the binaries need not re-execute themselves
# at start-up to set it.
ENV GLIBC_TUNABLES=glibc.malloc.hugetlb=1

# Numeric, so that Kubernetes' runAsNonRoot can verify it.
USER 10001:10001
WORKDIR /tmp
EXPOSE 8080

# SIGTERM drains: the daemon stops accepting, finishes and answers running and
# queued jobs (up to --grace / ANISOPARAM_GRACE seconds), then exits 0. Give
# `docker stop` a longer timeout than the grace: docker stop -t 40.
STOPSIGNAL SIGTERM

# GET /livez on the address and port the daemon really listens on: the
# script reads ANISOPARAM_BIND/ANISOPARAM_PORT and then --bind/--port from the
# daemon's command line, as the daemon does (docker/healthcheck.sh).
HEALTHCHECK --interval=15s --timeout=5s --start-period=5s --retries=3 \
    CMD ["/bin/sh", "/usr/local/bin/anisoparam-healthcheck"]

ENTRYPOINT ["/usr/local/bin/anisoparamd"]
