#!/bin/sh
# Installs the Debian packages anisoparam's build, tests and benchmarks need,
# only those that are missing. Used by the README, .ci/run and docker/.
#   scripts/install-deps.sh            build + tests (+ nginx for the scale-out test,
#                                      node and npm, and `npm ci` of tests/openapi:
#                                      the OpenAPI validators and client generator)
#   scripts/install-deps.sh --build    build only (the Dockerfile's build stage)
#   scripts/install-deps.sh --bench    also the load generator for `make bench`
set -eu

BUILD_PKGS="build-essential pkg-config libsuitesparse-dev libopenblas-dev libmicrohttpd-dev libcjson-dev"
TEST_PKGS="libcurl4-openssl-dev curl nginx-light"
BENCH_PKGS="wrk"

case "${1:-}" in
--build) PKGS="$BUILD_PKGS" ;;
--bench) PKGS="$BUILD_PKGS $TEST_PKGS $BENCH_PKGS" ;;
*) PKGS="$BUILD_PKGS $TEST_PKGS" ;;
esac

missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
# node and npm: by command, since they may come from elsewhere than Debian
# (Debian 12's nodejs 18.20 is recent enough).
if [ "${1:-}" != "--build" ]; then
    command -v node >/dev/null 2>&1 || missing="$missing nodejs"
    command -v npm >/dev/null 2>&1 || missing="$missing npm"
fi

if [ -n "$missing" ]; then
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    echo "installing:$missing" >&2
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends $missing
fi

# The npm packages of the OpenAPI checks, exactly as package-lock.json pins
# them, when node_modules is missing or older than the lockfile.
if [ "${1:-}" != "--build" ]; then
    dir=$(cd "$(dirname "$0")/.." && pwd)/tests/openapi
    stamp=$dir/node_modules/.package-lock.json
    if [ ! -f "$stamp" ] || [ "$dir/package-lock.json" -nt "$stamp" ]; then
        echo "installing: tests/openapi/node_modules (npm ci)" >&2
        (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
    fi
fi
