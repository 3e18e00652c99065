#!/bin/sh
# rss_after.sh -- the daemon's resident memory (VmRSS) before, at the peak
# of (VmHWM) and after one large job, to see what malloc_trim gives back.
#
#   tests/bench/rss_after.sh DAEMON MESH.obj [GRID]
set -eu
daemon=$1 mesh=$2 grid=${3:-256}
port=${PORT:-18933}
"$daemon" --port "$port" --workers 1 --max-body 1G >/dev/null 2>&1 &
pid=$!
until curl -s -o /dev/null "http://127.0.0.1:$port/livez"; do sleep 0.05; done
kb() { awk -v k="$1:" '$1 == k {print int($2 / 1024)}' /proc/$pid/status; }
before=$(kb VmRSS)
st=$(curl -s -o /dev/null -w '%{http_code}' -H 'Content-Type: model/obj' --data-binary @"$mesh" \
    "http://127.0.0.1:$port/v1/parameterize?grid=${grid}x${grid}")
sleep 1
echo "status $st  before $before MB  peak $(kb VmHWM) MB  after $(kb VmRSS) MB"
kill $pid
wait $pid 2>/dev/null || true
