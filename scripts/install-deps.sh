#!/bin/sh
# Installs the Debian packages anisoparam's build, tests and benchmarks need,
# only those that are missing. Used by the README, .ci/run and docker/.
#   scripts/install-deps.sh            build + tests (+ nginx for the scale-out test)
#   scripts/install-deps.sh --build    build only (the Dockerfile's build stage)
#   scripts/install-deps.sh --bench    also the load generator and CGAL (the reference
#                                      point) for `make bench`
set -eu

BUILD_PKGS="build-essential pkg-config libsuitesparse-dev libopenblas-dev libmicrohttpd-dev libcjson-dev"
TEST_PKGS="libcurl4-openssl-dev curl nginx-light"
BENCH_PKGS="wrk libcgal-dev libeigen3-dev libgmp-dev libmpfr-dev"

case "${1:-}" in
--build) PKGS="$BUILD_PKGS" ;;
--bench) PKGS="$BUILD_PKGS $TEST_PKGS $BENCH_PKGS" ;;
*) PKGS="$BUILD_PKGS $TEST_PKGS" ;;
esac

missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "installing:$missing" >&2
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends $missing
