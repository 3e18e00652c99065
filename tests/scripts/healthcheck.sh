#!/bin/sh
# healthcheck.sh -- docker/healthcheck.sh (the image's HEALTHCHECK) against a
# real anisoparamd: it must probe where the daemon listens, taking
# ANISOPARAM_BIND/ANISOPARAM_PORT and then --bind/--port from the daemon's
# command line (HEALTHCHECK_PID points it at this daemon instead of PID 1),
# answer 0 while /livez answers and 1 once nothing listens there.
# Runs in a private network namespace (unshare -n) when it can, so fixed
# ports are free; otherwise it picks free ones. Needs busybox (wget), as the
# image does. Prints 'ok'/'not ok' lines and 'N passed, M failed'.
#
#   BUILD=build sh tests/scripts/healthcheck.sh

if [ -z "${BASH_VERSION:-}" ]; then
    exec bash "$0" "$@"
fi
set -u
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${BUILD:-build}
case $BUILD in /*) ;; *) BUILD=$PWD/$BUILD ;; esac
DAEMON=$BUILD/anisoparamd
HC=$ROOT/docker/healthcheck.sh
pass=0
fail=0
ok() { echo "ok - $*"; pass=$((pass + 1)); }
notok() { echo "not ok - $*"; fail=$((fail + 1)); }
finish() {
    echo "$pass passed, $fail failed"
    [ "$fail" -eq 0 ]
    exit $?
}

if [ ! -x "$DAEMON" ] || ! command -v busybox >/dev/null 2>&1; then
    notok "cannot run: needs $DAEMON (make) and busybox (scripts/install-deps.sh)"
    finish
fi
if [ "${HC_IN_NETNS:-}" != 1 ] && command -v unshare >/dev/null 2>&1 && command -v ip >/dev/null 2>&1 \
    && unshare -n true 2>/dev/null; then
    HC_IN_NETNS=1 BUILD=$BUILD exec unshare -n bash "$0" "$@"
fi
[ "${HC_IN_NETNS:-}" = 1 ] && ip link set lo up

free_port() { # a port nothing listens on
    local p
    for _ in $(seq 1 50); do
        p=$((20000 + RANDOM % 20000))
        (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null || { echo "$p"; return; }
    done
    echo 0
}
LOG=$(mktemp)
PID=""
trap '[ -n "$PID" ] && kill -KILL "$PID" 2>/dev/null; rm -f "$LOG"' EXIT

# start ENV... -- ARGS...: the daemon with these variables and flags, until it listens.
start() {
    local envs=()
    while [ "$1" != -- ]; do envs+=("$1"); shift; done
    shift
    env "${envs[@]}" "$DAEMON" --workers 1 "$@" 2>"$LOG" &
    PID=$!
    for _ in $(seq 1 100); do
        grep -q 'listening on' "$LOG" && return 0
        sleep 0.05
    done
    return 1
}
stop() {
    kill -TERM "$PID" 2>/dev/null
    wait "$PID" 2>/dev/null
    PID=""
}
probe() { # probe ENV...: the script's exit status for the running daemon
    env HEALTHCHECK_PID="$PID" "$@" sh "$HC" >/dev/null 2>&1
}

P1=$(free_port)
P2=$(free_port)
# The daemon's flag wins over its variable, and the probe follows it.
start ANISOPARAM_PORT="$P2" -- --bind 127.0.0.1 --port "$P1"
probe ANISOPARAM_PORT="$P2" ANISOPARAM_BIND=0.0.0.0
r=$?
[ $r -eq 0 ] && ok "--port $P1 over ANISOPARAM_PORT=$P2: probed on $P1 (exit 0)" \
    || notok "--port $P1 over ANISOPARAM_PORT=$P2: exit $r ($(grep listening "$LOG"))"
stop
# The variables alone, and the --name=value form.
start ANISOPARAM_PORT="$P2" ANISOPARAM_BIND=127.0.0.1 --
probe ANISOPARAM_PORT="$P2" ANISOPARAM_BIND=127.0.0.1
r=$?
[ $r -eq 0 ] && ok "ANISOPARAM_PORT=$P2 alone: exit 0" || notok "ANISOPARAM_PORT=$P2 alone: exit $r"
stop
start -- --port="$P1" --bind=127.0.0.1
probe ANISOPARAM_PORT="$P2"
r=$?
[ $r -eq 0 ] && ok "--port=$P1 --bind=127.0.0.1: exit 0" || notok "--port=$P1 --bind=127.0.0.1: exit $r"
# The same daemon probed with a command line that names another port fails:
# the script did read the flags (and nothing listens on $P2).
probe ANISOPARAM_PORT="$P2" HEALTHCHECK_PID=$$
r=$?
[ $r -eq 1 ] && ok "probing port $P2, where nothing listens: exit 1" \
    || notok "probing port $P2, where nothing listens: exit $r, expected 1"
stop
# A wildcard bind is probed on loopback; a stopped daemon fails the check.
start -- --bind 0.0.0.0 --port "$P1"
probe
r=$?
[ $r -eq 0 ] && ok "--bind 0.0.0.0: probed on 127.0.0.1 (exit 0)" || notok "--bind 0.0.0.0: exit $r"
SAVED=$PID
stop
probe HEALTHCHECK_PID="$SAVED" ANISOPARAM_PORT="$P1"
r=$?
[ $r -eq 1 ] && ok "after the daemon stopped: exit 1" || notok "after the daemon stopped: exit $r, expected 1"
finish
