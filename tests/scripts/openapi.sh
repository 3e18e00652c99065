#!/bin/sh
# openapi.sh -- the API contract: runs tests/openapi/check.mjs, which starts
# the real daemon ($BUILD/anisoparamd) and checks that the OpenAPI document
# it serves is valid for two validators, that real answers (its own
# representative set, and every answer the C HTTP tests recorded in
# $AP_HTTP_RECORD) match the document's schemas, that the request schema
# and the server agree, and that a generated TypeScript client compiles and
# runs. Prints 'ok'/'not ok' lines and 'N passed, M failed'.
#
# Needs node >= 18.17 and npm, and the packages pinned by
# tests/openapi/package-lock.json in tests/openapi/node_modules
# (scripts/install-deps.sh runs npm ci). Without node or npm the checks are
# skipped with a message, except under CI ($CI set), where that fails. If the packages are missing or older than the
# lockfile, they are installed from npm's cache (npm ci --offline, no
# network); if that fails, the test fails and says what to run.
#
#   BUILD=build sh tests/scripts/openapi.sh
set -u
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${BUILD:-build}
case $BUILD in /*) ;; *) BUILD=$PWD/$BUILD ;; esac
DIR=$ROOT/tests/openapi

if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    if [ -n "${CI:-}" ]; then
        echo "not ok 1 - the OpenAPI checks need node and npm (scripts/install-deps.sh installs them)"
        echo "0 passed, 1 failed"
        exit 1
    fi
    echo "# openapi: skipped: node and npm are not installed (scripts/install-deps.sh installs them)"
    echo "0 passed, 0 failed, 1 skipped"
    exit 0
fi
if ! node -e 'const [a, b] = process.versions.node.split(".").map(Number); process.exit(a > 18 || (a === 18 && b >= 17) ? 0 : 1)'; then
    echo "# openapi: skipped: node $(node --version) is older than 18.17"
    echo "0 passed, 0 failed, 1 skipped"
    exit 0
fi
stamp=$DIR/node_modules/.package-lock.json
if [ ! -f "$stamp" ] || [ "$DIR/package-lock.json" -nt "$stamp" ]; then
    echo "# openapi: installing tests/openapi/node_modules from npm's cache (npm ci --offline)"
    if ! (cd "$DIR" && npm ci --offline --no-audit --no-fund --loglevel=error >&2); then
        echo "not ok - tests/openapi/node_modules is missing or older than package-lock.json" \
            "and npm's cache cannot install it offline: run scripts/install-deps.sh (npm ci)"
        echo "0 passed, 1 failed"
        exit 1
    fi
fi
exec node "$DIR/check.mjs" "$BUILD" ${AP_HTTP_RECORD:+"$AP_HTTP_RECORD"}
