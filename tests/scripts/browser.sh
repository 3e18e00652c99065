#!/bin/sh
# The web viewer in a real browser: tests/browser/viewer.test.mjs drives
# Debian's Chromium with playwright-core (pinned in tests/browser/
# package-lock.json, installed here with `npm ci` when missing) against
# build/anisoparamd. Screenshots go to $BUILD/browser/.
# Without Chromium or Node.js >= 20 (scripts/install-deps.sh installs
# Chromium, and Node.js where there is none) the test is skipped, except
# under CI, where that is a failure.
BUILD=${BUILD:-build}
export BUILD
dir=tests/browser

missing=""
command -v node >/dev/null 2>&1 || missing="$missing node"
command -v node >/dev/null 2>&1 && [ "$(node -p 'process.versions.node.split(".")[0]')" -lt 20 ] &&
    missing="$missing node>=20"
command -v npm >/dev/null 2>&1 || missing="$missing npm"
[ -x /usr/lib/chromium/chromium ] || [ -x /usr/bin/chromium ] || [ -n "${CHROMIUM:-}" ] || missing="$missing chromium"
if [ -n "$missing" ]; then
    if [ -n "${CI:-}" ]; then
        echo "not ok 1 - browser tests: missing$missing"
        echo "0 passed, 1 failed"
        exit 1
    fi
    echo "# skipped: missing$missing (scripts/install-deps.sh installs them)"
    echo "0 passed, 0 failed, 1 skipped"
    exit 0
fi

# npm ci only when the installed playwright-core is not the locked one.
want=$(node -e 'console.log(require("./'"$dir"'/package-lock.json").packages["node_modules/playwright-core"].version)')
have=$(node -e 'try{console.log(require("./'"$dir"'/node_modules/playwright-core/package.json").version)}catch(e){}')
if [ "$want" != "$have" ]; then
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error) >&2 || {
        echo "not ok 1 - npm ci in $dir failed"
        echo "0 passed, 1 failed"
        exit 1
    }
fi
exec node "$dir/viewer.test.mjs"
