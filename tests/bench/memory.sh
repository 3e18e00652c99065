#!/bin/sh
# memory.sh -- the daemon's peak resident memory (VmHWM) for one request of
# each body form and size, parsed but not solved (?beta=x is refused after
# the body has been read), and for the same body refused by --max-vertices.
#
#   tests/bench/memory.sh DAEMON MESH.obj MESH.json...   (pairs: same mesh)
#
# Prints one line per case: form, body bytes, VmHWM of the idle daemon and
# after the request, both in MB. A fresh daemon per case: VmHWM never falls.
set -eu
daemon=$1
shift
port=${PORT:-18931}

hwm() { awk '/VmHWM/ {print int($2 / 1024)}' /proc/"$1"/status; }

one() { # form file maxv
    form=$1 file=$2 maxv=$3
    "$daemon" --port "$port" --workers 1 --max-body 1G --max-vertices "$maxv" >/dev/null 2>&1 &
    pid=$!
    i=0
    until curl -s -o /dev/null "http://127.0.0.1:$port/livez"; do
        i=$((i + 1)); [ $i -lt 100 ] || { kill $pid; return 1; }; sleep 0.05
    done
    idle=$(hwm $pid)
    url="http://127.0.0.1:$port/v1/parameterize?beta=x"
    case $form in
    json) st=$(curl -s -o /dev/null -w '%{http_code}' -H 'Content-Type: application/json' --data-binary @"$file" "$url") ;;
    obj) st=$(curl -s -o /dev/null -w '%{http_code}' -H 'Content-Type: model/obj' --data-binary @"$file" "$url") ;;
    multipart) st=$(curl -s -o /dev/null -w '%{http_code}' -F "mesh=@$file" "$url") ;;
    esac
    peak=$(hwm $pid)
    kill $pid; wait $pid 2>/dev/null || true
    printf '%-10s %10d bytes  max-vertices %-8s  status %s  idle %5d MB  peak %6d MB\n' \
        "$form" "$(stat -c %s "$file")" "$maxv" "$st" "$idle" "$peak"
}

for f in "$@"; do
    case $f in
    *.json) one json "$f" 0; one json "$f" 1000 ;;
    *.obj) one obj "$f" 0; one multipart "$f" 0 ;;
    esac
done
