#!/bin/sh
# healthcheck.sh -- the image's HEALTHCHECK: GET /livez where anisoparamd
# really listens. The daemon takes its address and port from ANISOPARAM_BIND
# and ANISOPARAM_PORT, then from --bind/--port on its command line (a flag
# wins, the last one of each), so this reads them in the same order: the
# environment, then the daemon's own argv (/proc/1/cmdline: it is the
# container's PID 1). `docker run anisoparam --port 9000` is probed on 9000.
#
# A wildcard bind (0.0.0.0, ::, empty) is probed on loopback; any other
# address is probed on itself (loopback would not answer there).
# Exit 0 when /livez answers 200, 1 otherwise (Docker's convention).
#   HEALTHCHECK_PID  the daemon's pid (default 1; for tests outside a container)
set -u

bind=${ANISOPARAM_BIND:-127.0.0.1}
port=${ANISOPARAM_PORT:-8080}
cmdline=/proc/${HEALTHCHECK_PID:-1}/cmdline
if [ -r "$cmdline" ]; then
    # argv, one per line; a value may follow its flag or be joined with '='.
    flags=$(tr '\0' '\n' <"$cmdline" | awk '
        want { print want "=" $0; want = ""; next }
        $0 == "--bind" || $0 == "--port" { want = substr($0, 3); next }
        /^--(bind|port)=/ { print substr($0, 3) }')
    for f in $flags; do
        case $f in
        bind=*) bind=${f#bind=} ;;
        port=*) port=${f#port=} ;;
        esac
    done
fi

case $port in
'' | *[!0-9]* | 0)
    echo "healthcheck: cannot probe port '$port' (ANISOPARAM_PORT / --port)" >&2
    exit 1
    ;;
esac
case $bind in
'' | 0.0.0.0 | '*') host=127.0.0.1 ;;
:: | '[::]') host='[::1]' ;;
\[*) host=$bind ;;
*:*) host="[$bind]" ;;
*) host=$bind ;;
esac

# busybox wget: the image has no curl (see docker/Dockerfile). No -T: Debian
# 12's busybox 1.35 wget crashes (SIGSEGV) with it after a successful fetch;
# the HEALTHCHECK's --timeout bounds the wait instead.
busybox wget -q -O /dev/null "http://$host:$port/livez" || exit 1
