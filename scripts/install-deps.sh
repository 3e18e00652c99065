#!/bin/sh
# Installs the Debian packages anisoparam's build, tests and benchmarks need,
# only those that are missing. Used by the README, .ci/run and docker/.
#   scripts/install-deps.sh            build + tests (+ nginx for the scale-out test,
#                                      Chromium for the viewer's browser test, clang
#                                      for make fuzz, and `npm ci` of tests/openapi:
#                                      the OpenAPI checks)
#   scripts/install-deps.sh --build    build only (the Dockerfile's build stage)
#   scripts/install-deps.sh --bench    also the load generator and CGAL (the reference
#                                      point) for `make bench`
set -eu

# libjs-three: three.js, embedded in the daemon at build time for the web
# viewer (server/static_files.c); the runtime needs nothing of it. cairo draws
# the pictures (api/picture*.c). zlib: gzip request and response bodies
# (api/gzip.c).
BUILD_PKGS="build-essential pkg-config libsuitesparse-dev libopenblas-dev libmicrohttpd-dev libcjson-dev libcairo2-dev libjs-three zlib1g-dev"
# chromium: the viewer's browser test (tests/scripts/browser.sh), which also
# needs Node.js >= 20 and npm (playwright-core comes from npm, pinned);
# libexpat1-dev reads the SVG pictures back in the tests. clang and
# libclang-rt-dev (libFuzzer and the sanitizer runtimes, a Recommends of
# clang that --no-install-recommends leaves out): `make fuzz`. busybox: its
# wget is the image's health check, which tests/scripts/healthcheck.sh runs.
TEST_PKGS="libcurl4-openssl-dev curl nginx-light libexpat1-dev chromium clang libclang-rt-dev busybox"
BENCH_PKGS="wrk libcgal-dev libeigen3-dev libgmp-dev libmpfr-dev"

case "${1:-}" in
--build) PKGS="$BUILD_PKGS" ;;
--bench) PKGS="$BUILD_PKGS $TEST_PKGS $BENCH_PKGS" ;;
*) PKGS="$BUILD_PKGS $TEST_PKGS" ;;
esac
# Node.js: Debian's only where there is none (a newer one may be installed
# from elsewhere, and Debian's npm would conflict with it).
case " $PKGS " in
*" chromium "*) command -v node >/dev/null 2>&1 || PKGS="$PKGS nodejs npm" ;;
esac

missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    echo "installing:$missing" >&2
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends $missing
fi

# The npm packages of the OpenAPI checks (tests/scripts/openapi.sh), exactly
# as tests/openapi/package-lock.json pins them, when node_modules is missing
# or older than the lockfile. (The browser test installs its own.)
if [ "${1:-}" != "--build" ] && command -v npm >/dev/null 2>&1; then
    dir=$(cd "$(dirname "$0")/.." && pwd)/tests/openapi
    stamp=$dir/node_modules/.package-lock.json
    if [ ! -f "$stamp" ] || [ "$dir/package-lock.json" -nt "$stamp" ]; then
        echo "installing: tests/openapi/node_modules (npm ci)" >&2
        (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
    fi
fi
