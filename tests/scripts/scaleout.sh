#!/bin/sh
# scaleout.sh -- the scale-out test of docker/compose.yaml, without Docker:
# three anisoparamd processes on loopback behind a real nginx (Debian's
# /usr/sbin/nginx) running docker/nginx.conf with only its upstream server
# addresses replaced. Checks that
#   1. a few hundred concurrent POST /v1/parameterize through nginx all
#      answer 200 with a result document, identical whichever replica served;
#   2. every replica served some of them (its own request log on stderr),
#      and the replicas' 200s add up to the client's;
#   3. SIGTERM to one replica in the middle of the run loses no request: it
#      drains (answers what it had, exits 0) and nginx sends the rest elsewhere;
#   4. when every replica is full, a request tried on each gets the last
#      daemon's own 503 queue_full + Retry-After passed through (phase 0: a
#      slow job on each and their queues filled with small ones, so the state
#      is known when the request is sent); under an overload the client gets
#      503 + Retry-After (a daemon's, or nginx's own once it has marked every
#      replica failed), never another error, and the service is live again
#      afterwards;
#   5. nginx restarted while a replica is down starts, and the other
#      replicas serve every request.
# Runs in a private network namespace (unshare -n) when it can, so that
# nginx.conf's own `listen 8080` is used as it is and nothing collides with
# other servers on this machine; otherwise the listen port is rewritten too.
# Prints 'ok'/'not ok' lines and a final 'N passed, M failed'; exits non-zero
# on any failure. A missing daemon, nginx or curl is a failure, not a skip.
#
#   BUILD=build sh tests/scripts/scaleout.sh
#   knobs: SCALEOUT_REQUESTS (300), SCALEOUT_CONCURRENCY (8), SCALEOUT_OVERLOAD (48)

if [ -z "${BASH_VERSION:-}" ]; then
    exec bash "$0" "$@"
fi
set -u

ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${BUILD:-build}
case $BUILD in /*) ;; *) BUILD=$PWD/$BUILD ;; esac
DAEMON=$BUILD/anisoparamd
NGINX_BIN=${NGINX_BIN:-/usr/sbin/nginx}
unset NGINX   # nginx reads $NGINX as a list of inherited sockets
CONF_SRC=$ROOT/docker/nginx.conf
MESH=$ROOT/examples/patch.obj
[ -f "$MESH" ] || MESH=$ROOT/tests/data/meshes/nefertiti.obj
REQUESTS=${SCALEOUT_REQUESTS:-300}
CONC=${SCALEOUT_CONCURRENCY:-8}
OVERLOAD=${SCALEOUT_OVERLOAD:-48}
QUEUE=8               # per replica: capacity >= CONC even with one replica stopped
NREP=3
STOP=2                # the replica that gets SIGTERM mid-run

pass=0
fail=0
ok() { echo "ok - $*"; pass=$((pass + 1)); }
notok() { echo "not ok - $*"; fail=$((fail + 1)); }
check() { # check COND-EXIT-STATUS MESSAGE
    if [ "$1" -eq 0 ]; then ok "$2"; else notok "$2"; fi
}
alive() { # a running (not zombie) process
    [ -r "/proc/$1/stat" ] && ! grep -q '^[0-9]* (.*) Z' "/proc/$1/stat" 2>/dev/null
}
wait_for() { # wait_for PID SECONDS: its exit status (137 if it had to be killed at the deadline)
    local i
    for ((i = 0; i < $2 * 10; i++)); do
        alive "$1" || break
        sleep 0.1
    done
    alive "$1" && kill -KILL "$1" 2>/dev/null
    wait "$1"
}
finish() {
    echo "$pass passed, $fail failed"
    [ "$fail" -eq 0 ]
    exit $?
}

# ---------------------------------------------------------------- prerequisites
missing=""
[ -x "$DAEMON" ] || missing="$missing $DAEMON (run make first)"
[ -x "$NGINX_BIN" ] || { NGINX_BIN=$(command -v nginx 2>/dev/null || true); [ -n "$NGINX_BIN" ] && [ -x "$NGINX_BIN" ]; } \
    || missing="$missing nginx (Debian package nginx-light: scripts/install-deps.sh)"
command -v curl >/dev/null 2>&1 || missing="$missing curl (scripts/install-deps.sh)"
[ -f "$CONF_SRC" ] || missing="$missing $CONF_SRC"
[ -f "$MESH" ] || missing="$missing $MESH"
if [ -n "$missing" ]; then
    notok "scale-out test cannot run, missing:$missing"
    finish
fi

# --------------------------------------------- private network namespace if possible
if [ "${SCALEOUT_IN_NETNS:-}" != 1 ] && [ "${SCALEOUT_NO_NETNS:-}" != 1 ] \
    && command -v unshare >/dev/null 2>&1 && command -v ip >/dev/null 2>&1 \
    && unshare -n true 2>/dev/null; then
    SCALEOUT_IN_NETNS=1 BUILD=$BUILD NGINX_BIN=$NGINX_BIN exec unshare -n bash "$0" "$@"
fi
NETNS=0
if [ "${SCALEOUT_IN_NETNS:-}" = 1 ]; then
    ip link set lo up || { notok "cannot bring up loopback in the network namespace"; finish; }
    NETNS=1
fi

T0=$(date +%s.%N)
elapsed() { awk -v a="$T0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }

TMP=$(mktemp -d /tmp/scaleout.XXXXXX)
chmod 755 "$TMP"        # nginx's workers (nobody, when run as root) use temp files in it
PIDS=()
NGINX_PID=""
cleanup() {
    [ "$BASHPID" = "$$" ] || return 0     # never from a subshell
    for p in "${PIDS[@]}" $NGINX_PID; do
        kill -TERM "$p" 2>/dev/null
    done
    sleep 0.2
    for p in "${PIDS[@]}" $NGINX_PID; do
        kill -KILL "$p" 2>/dev/null
    done
    wait 2>/dev/null
    if [ "$fail" -ne 0 ] && [ -z "${SCALEOUT_KEEP:-}" ]; then
        for f in "$TMP"/r*.log "$TMP"/nginx/error.log; do
            [ -f "$f" ] || continue
            echo "--- last lines of $(basename "$f")"
            tail -n 8 "$f"
        done
    fi
    if [ -n "${SCALEOUT_KEEP:-}" ]; then echo "kept $TMP"; else rm -rf "$TMP"; fi
}
trap cleanup EXIT
trap 'notok "interrupted"; finish' INT TERM

# ---------------------------------------------------------------- three replicas
ADDRS=()
for i in $(seq 1 $NREP); do
    "$DAEMON" --bind 127.0.0.1 --port 0 --workers 1 --queue $QUEUE --grace 30 \
        --max-connections-per-ip 0 \
        2>"$TMP/r$i.log" &
    PIDS[$i]=$!
done
for i in $(seq 1 $NREP); do
    addr=""
    for _ in $(seq 1 100); do
        addr=$(sed -n 's|.*listening on http://\([^ /]*\).*|\1|p' "$TMP/r$i.log" | head -n 1)
        [ -n "$addr" ] && break
        alive "${PIDS[$i]}" || break
        sleep 0.1
    done
    if [ -z "$addr" ]; then
        notok "replica $i did not print 'listening on http://ADDR:PORT'"
        finish
    fi
    ADDRS[$i]=$addr
done
ok "3 replicas listening on ${ADDRS[*]}"

# ------------------------------------------- nginx with the repository's config
mkdir -p "$TMP/nginx"
chmod 755 "$TMP/nginx"
CONF=$TMP/nginx/nginx.conf
# Replace the address of the k-th `server` line between the markers with the
# k-th replica's; everything else in the file stays as it is.
awk -v addrs="${ADDRS[*]}" '
    BEGIN { n = split(addrs, a, " ") }
    /# BEGIN upstream-servers/ { inblock = 1; print; next }
    /# END upstream-servers/   { inblock = 0 }
    inblock && $1 == "server" { k++; if (k <= n) sub(/server[ \t]+[^ \t;]+/, "server " a[k]) }
    { print }
    END { if (k != n) { print "upstream block has " k " servers, expected " n > "/dev/stderr"; exit 1 } }
' "$CONF_SRC" >"$CONF" || { notok "could not adapt $CONF_SRC"; finish; }
NGPORT=8080
if [ "$NETNS" -eq 0 ]; then
    # Shared network: port 8080 may be taken. Rewrite the listen port as well.
    for _ in $(seq 1 50); do
        NGPORT=$((20000 + RANDOM % 20000))
        (exec 3<>"/dev/tcp/127.0.0.1/$NGPORT") 2>/dev/null || break
    done
    sed -i "s/^\([[:space:]]*listen[[:space:]]\+\)8080;/\1127.0.0.1:$NGPORT;/" "$CONF"
    echo "# no private network namespace (unshare -n): nginx listen port rewritten to $NGPORT"
fi
changed=$(diff "$CONF_SRC" "$CONF" | grep -c '^>')
expect=$NREP
[ "$NETNS" -eq 0 ] && expect=$((NREP + 1))
check "$([ "$changed" -eq "$expect" ]; echo $?)" \
    "nginx.conf adapted in $changed line(s): the upstream server addresses$([ "$NETNS" -eq 0 ] && echo ' and the listen port')"

NGOPTS=(-p "$TMP/nginx/" -c "$CONF" -e "$TMP/nginx/error.log" -g "daemon off; pid $TMP/nginx/nginx.pid;")
if ! "$NGINX_BIN" -t "${NGOPTS[@]}" >"$TMP/nginx/t.log" 2>&1; then
    notok "nginx -t rejects the adapted docker/nginx.conf: $(tr '\n' ' ' <"$TMP/nginx/t.log")"
    finish
fi
# start_nginx ACCESS_LOG: starts nginx (NGINX_PID) and waits until it proxies
# GET /livez; 0 when it does, 1 when it died or 10 s passed.
start_nginx() {
    "$NGINX_BIN" "${NGOPTS[@]}" >"$1" 2>>"$TMP/nginx/error.log" &
    NGINX_PID=$!
    for _ in $(seq 1 100); do
        [ "$(curl -s -o /dev/null -w '%{http_code}' --max-time 2 "$URL/livez")" = 200 ] && return 0
        alive "$NGINX_PID" || return 1
        sleep 0.1
    done
    return 1
}
URL=http://127.0.0.1:$NGPORT
start_nginx "$TMP/nginx/access.log"
up=$?
check $up "nginx ($NGINX_BIN) proxies GET /livez on port $NGPORT"
[ $up -eq 0 ] || finish

export URL MESH TMP
# A heavier patch: a bumpy 121x121 height field (14641 vertices, ~0.5 MB of OBJ).
BIG=$TMP/big.obj
awk 'BEGIN { n = 121
    for (j = 0; j < n; j++) for (i = 0; i < n; i++) {
        x = i / (n - 1); y = j / (n - 1)
        printf "v %.6f %.6f %.6f\n", x, y, 0.05 * sin(9 * x) * cos(7 * y) }
    for (j = 0; j < n - 1; j++) for (i = 0; i < n - 1; i++) {
        a = j * n + i + 1; b = a + 1; c = a + n; d = c + 1
        printf "f %d %d %d\nf %d %d %d\n", a, b, d, a, d, c } }' >"$BIG"
export BIG
# send DIR ID MESH QUERY -> DIR/ID.body, ID.hdr, ID.status ("code seconds")
send() {
    curl -s -o "$TMP/$1/$2.body" -D "$TMP/$1/$2.hdr" -w '%{http_code} %{time_total}\n' \
        --max-time 120 -H 'Content-Type: model/obj' --data-binary @"$3" \
        "$URL/v1/parameterize?$4" >"$TMP/$1/$2.tmp" 2>/dev/null
    mv "$TMP/$1/$2.tmp" "$TMP/$1/$2.status"
}
export -f send
secs_since() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }'; }
metric() { # metric ADDR NAME: a gauge's value from a replica's /metrics
    curl -s --max-time 2 "http://$1/metrics" | awk -v n="$2" '$1 == n { print $2; exit }'
}
count_log() { # count_log FILE STATUS: request log lines of POST /v1/parameterize with STATUS
    grep -cE " POST /v1/parameterize[^ ]* $2 |\"path\":\"/v1/parameterize[^\"]*\",\"status\":$2" "$1"
}

# ------------- phase 0: every replica full -> the daemon's own 503 reaches the client
# One slow job running on each replica (beta=auto: ten solves), then exactly
# enough small ones to fill their queues; while the slow ones run, a small
# request is tried on all three, each answers 503 queue_full, and nginx
# passes the last one on as it is (Retry-After, problem+json, the daemon's
# code). Small bodies, so the daemon reads them whole before it answers.
mkdir -p "$TMP/block" "$TMP/fill" "$TMP/probe"
echo "# phase 0: a slow job on each replica, $((NREP * QUEUE)) small ones queued, then one more"
BLOCK=()
for k in $(seq 1 $NREP); do
    send block "$k" "$BIG" "scheme=clamped&beta=auto&grid=128x128" &
    BLOCK+=($!)
done
all_metric() { # all_metric NAME VALUE: whether every replica reports NAME >= VALUE now
    local i v
    for i in $(seq 1 $NREP); do
        v=$(metric "${ADDRS[$i]}" "$1")
        [ "${v:-0}" -ge "$2" ] || return 1
    done
}
wait_busy() {
    for _ in $(seq 1 200); do all_metric anisoparam_workers_busy 1 && return 0; sleep 0.1; done
    return 1
}
full=1
if wait_busy; then
    seq 1 $((NREP * QUEUE)) | xargs -P $((NREP * QUEUE)) -I{} bash -c 'send fill {} "$MESH" ""' &
    FILL=$!
    for _ in $(seq 1 200); do
        all_metric anisoparam_queue_depth "$QUEUE" && { full=0; break; }
        sleep 0.1
    done
fi
busy_now=""
for i in $(seq 1 $NREP); do busy_now="$busy_now $(metric "${ADDRS[$i]}" anisoparam_queue_depth)"; done
send probe 1 "$MESH" ""
pcode=$(cut -d' ' -f1 "$TMP/probe/1.status" 2>/dev/null)
[ "$full" -eq 0 ] && [ "$pcode" = 503 ] && grep -qi '^retry-after: *[0-9]' "$TMP/probe/1.hdr" \
    && grep -qi '^content-type: *application/problem+json' "$TMP/probe/1.hdr" \
    && grep -q '"queue_full"' "$TMP/probe/1.body"
check $? "every replica full (queues:$busy_now): the daemon's own 503 queue_full + Retry-After reaches the client (got ${pcode:-none}: $(head -c 120 "$TMP/probe/1.body" 2>/dev/null))"
[ -n "${FILL:-}" ] && wait_for "$FILL" 120
for p in "${BLOCK[@]}"; do wait_for "$p" 120; done
f200=$(cat "$TMP"/fill/*.status "$TMP"/block/*.status 2>/dev/null | awk '$1 == 200' | wc -l)
check "$([ "$f200" -eq $((NREP * QUEUE + NREP)) ]; echo $?)" \
    "the $((NREP * QUEUE + NREP)) jobs that filled them all answered 200 ($f200)"

# ------------------- phase 1: more than all replicas can hold -> 503 + Retry-After
# $OVERLOAD heavy requests at once against 3 x (1 worker + $QUEUE queued).
mkdir -p "$TMP/over"
echo "# phase 1: $OVERLOAD heavy requests at once (14641 vertices, 128x128 grid)"
P=$(date +%s.%N)
seq 1 "$OVERLOAD" | xargs -P "$OVERLOAD" -I{} bash -c 'send over {} "$BIG" "scheme=clamped&grid=128x128"'
OVER_SECS=$(secs_since "$P")
o200=0; o503=0; oother=0; ra=0; fromd=0
for i in $(seq 1 "$OVERLOAD"); do
    s=$(cut -d' ' -f1 "$TMP/over/$i.status" 2>/dev/null)
    case $s in
    200) o200=$((o200 + 1)) ;;
    503)
        o503=$((o503 + 1))
        grep -qi '^retry-after: *[0-9]' "$TMP/over/$i.hdr" && grep -qi '^content-type: *application/problem+json' \
            "$TMP/over/$i.hdr" && ra=$((ra + 1))
        grep -q 'upstream_unavailable' "$TMP/over/$i.body" || fromd=$((fromd + 1))
        ;;
    *) oother=$((oother + 1)) ;;
    esac
done
check "$([ "$o503" -gt 0 ] && [ "$oother" -eq 0 ] && [ "$ra" -eq "$o503" ] && [ "$o200" -gt 0 ]; echo $?)" \
    "all full: $o200 x 200, $o503 x 503 + Retry-After + problem+json ($ra), $oother other, in $OVER_SECS s"
echo "# $fromd of the $o503 503s were a daemon's own, the rest nginx's, once it had marked every replica failed"
# nginx leaves a failed replica out for fail_timeout (5 s, counted in whole
# seconds, so up to 6 s), then lets one request through to it and the rest
# only once that one has succeeded. The overload marked every replica failed
# (in the upstream's shared zone: for every nginx worker), so wait until a
# request is answered 200 again: from then on a replica is live and a burst
# is served by it while the others get their one trial request each.
s=""
for _ in $(seq 1 30); do
    s=$(curl -s -o /dev/null -w '%{http_code}' --max-time 60 -H 'Content-Type: model/obj' \
        --data-binary @"$MESH" "$URL/v1/parameterize")
    [ "$s" = 200 ] && break
    sleep 0.5
done
check "$([ "$s" = 200 ]; echo $?)" "after the overload the service answers 200 again"
base=()
for i in $(seq 1 $NREP); do
    base[$i]=$(count_log "$TMP/r$i.log" 200)
done

# ----------------------------------- phase 2: concurrent load, SIGTERM to one replica
QUERY='scheme=clamped&beta=0&grid=32x32'
export QUERY
mkdir -p "$TMP/out" "$TMP/slow"
echo "# phase 2: $REQUESTS requests, $CONC at a time; at $((REQUESTS / 3)) answers, 6 heavy ones, then SIGTERM to replica $STOP while it is solving"
P=$(date +%s.%N)
seq 1 "$REQUESTS" | xargs -P "$CONC" -I{} bash -c 'send out {} "$MESH" "$QUERY"' &
XARGS=$!
stopped_at=""
busy=""
SLOW=()
for _ in $(seq 1 2400); do
    n=$(find "$TMP/out" -name '*.status' | wc -l)
    if [ -z "$stopped_at" ] && [ "$n" -ge $((REQUESTS / 3)) ]; then
        # Heavy requests so that the replica has work in hand when it is stopped.
        for k in 1 2 3 4 5 6; do
            send slow "$k" "$BIG" "scheme=clamped&grid=64x64" &
            SLOW+=($!)
        done
        for _ in $(seq 1 50); do
            busy=$(metric "${ADDRS[$STOP]}" anisoparam_workers_busy)
            [ "${busy:-0}" -ge 1 ] && break
            sleep 0.1
        done
        kill -TERM "${PIDS[$STOP]}"
        stopped_at=$n
    fi
    alive "$XARGS" || break
    sleep 0.05
done
wait_for "$XARGS" 180
for p in "${SLOW[@]}"; do wait_for "$p" 120; done
LOAD_SECS=$(secs_since "$P")

rc=""
if [ -n "$stopped_at" ]; then
    wait_for "${PIDS[$STOP]}" 40
    rc=$?
fi
# The drain as the replica logged it: from "draining" to "stopped".
t1=$(sed -n 's/^\([0-9T:.-]*Z\) .*draining.*/\1/p' "$TMP/r$STOP.log" | head -n 1)
t2=$(sed -n 's/^\([0-9T:.-]*Z\) .*stopped.*/\1/p' "$TMP/r$STOP.log" | tail -n 1)
DRAIN_SECS="?"
[ -n "$t1" ] && [ -n "$t2" ] && DRAIN_SECS=$(awk -v a="$(date -d "$t1" +%s.%N)" -v b="$(date -d "$t2" +%s.%N)" \
    'BEGIN { printf "%.2f", b - a }')
check "$([ -n "$stopped_at" ] && [ "${busy:-0}" -ge 1 ]; echo $?)" \
    "SIGTERM to replica $STOP after $stopped_at answers, with ${busy:-0} worker(s) busy"
check "$([ "$rc" = 0 ]; echo $?)" "replica $STOP drained and exited 0 (status ${rc:-none}; drain took $DRAIN_SECS s)"
unset 'PIDS[$STOP]'

got=$(find "$TMP/out" -name '*.status' | wc -l)
n200=$(cat "$TMP"/out/*.status 2>/dev/null | awk '$1 == 200' | wc -l)
others=$(cat "$TMP"/out/*.status 2>/dev/null | awk '$1 != 200 { print $1 }' | sort | uniq -c | tr -s ' \n' ' ')
lat=$(cat "$TMP"/out/*.status | sort -k2 -n | awk '{ a[NR] = $2 } END { printf "median %.3f s, max %.3f s", a[int((NR + 1) / 2)], a[NR] }')
check "$([ "$got" -eq "$REQUESTS" ] && [ "$n200" -eq "$REQUESTS" ]; echo $?)" \
    "all $REQUESTS requests answered 200 ($n200 of $got${others:+; others:$others}) in $LOAD_SECS s ($lat)"
s200=$(cat "$TMP"/slow/*.status 2>/dev/null | awk '$1 == 200' | wc -l)
check "$([ "$s200" -eq 6 ]; echo $?)" "the 6 heavy requests sent around the SIGTERM answered 200 ($s200)"

# Each body is a result document; all are the same up to timing_ms.
bad=0
first=""
same=0
for f in "$TMP"/out/*.body; do
    if ! grep -q '"uv"' "$f"; then bad=$((bad + 1)); continue; fi
    norm=$(tr -d ' \n' <"$f" | sed 's/"timing_ms":{[^}]*}//' | md5sum | cut -d' ' -f1)
    [ -z "$first" ] && first=$norm
    [ "$norm" = "$first" ] && same=$((same + 1))
done
check "$([ "$bad" -eq 0 ]; echo $?)" "every response is a JSON document with \"uv\" ($bad without)"
check "$([ "$same" -eq "$REQUESTS" ]; echo $?)" \
    "all $REQUESTS documents are identical apart from timing_ms ($same match the first)"

# Per replica: its own request log lines on stderr (one per request).
total=0
counts=""
every=0
for i in $(seq 1 $NREP); do
    c=$(($(count_log "$TMP/r$i.log" 200) - ${base[$i]}))
    counts="$counts r$i=$c"
    total=$((total + c))
    [ "$c" -gt 0 ] || every=1
done
check $every "every replica served some in phase 2:$counts"
check "$([ "$total" -eq $((REQUESTS + 6)) ]; echo $?)" \
    "the replicas' 200s add up to the client's ($total = $REQUESTS + 6)"
drain=$(sed -n 's/.*draining \([0-9]*\) request.*/\1/p' "$TMP/r$STOP.log" | head -n 1)
after=$(awk '/draining/ { d = 1; next } d && /POST \/v1\/parameterize[^ ]* 200 |"status":200/ { n++ } END { print n + 0 }' \
    "$TMP/r$STOP.log")
check "$([ "$after" -ge 1 ]; echo $?)" \
    "replica $STOP answered $after request(s) 200 after SIGTERM (it reported ${drain:-?} in hand)"
ng=$(awk '/POST \/v1\/parameterize/ && / 200 / { sub(/.*upstream=/, ""); sub(/ upstream_status=.*/, ""); sub(/.*, /, ""); print }' \
    "$TMP/nginx/access.log" | sort | uniq -c | awk '{ printf " %s:%s", $2, $1 }')
retried=$(grep -c 'upstream=[^ ]*, ' "$TMP/nginx/access.log")
echo "# nginx access log, 200s by upstream (both phases):$ng; $retried request(s) went to a second replica"

# ------------------- phase 3: nginx restarted while a replica is down
# Replica $STOP has exited (phase 2). A new nginx must start with its server
# line pointing at nothing and serve every request from the other two.
RESTART_REQUESTS=60
kill -TERM "$NGINX_PID"
wait_for "$NGINX_PID" 20
NGINX_PID=""
echo "# phase 3: nginx restarted with replica $STOP down, $RESTART_REQUESTS requests, $CONC at a time"
for i in "${!PIDS[@]}"; do
    base[$i]=$(count_log "$TMP/r$i.log" 200)
done
start_nginx "$TMP/nginx/access3.log"
check $? "nginx starts again with replica $STOP (${ADDRS[$STOP]}) down and proxies GET /livez"
mkdir -p "$TMP/after"
seq 1 "$RESTART_REQUESTS" | xargs -P "$CONC" -I{} bash -c 'send after {} "$MESH" "$QUERY"'
a200=$(cat "$TMP"/after/*.status 2>/dev/null | awk '$1 == 200' | wc -l)
aothers=$(cat "$TMP"/after/*.status 2>/dev/null | awk '$1 != 200 { print $1 }' | sort | uniq -c | tr -s ' \n' ' ')
check "$([ "$a200" -eq "$RESTART_REQUESTS" ]; echo $?)" \
    "after the restart all $RESTART_REQUESTS requests answered 200 ($a200${aothers:+; others:$aothers})"
total=0
counts=""
for i in "${!PIDS[@]}"; do
    c=$(($(count_log "$TMP/r$i.log" 200) - ${base[$i]}))
    counts="$counts r$i=$c"
    total=$((total + c))
done
check "$([ "$total" -eq "$RESTART_REQUESTS" ]; echo $?)" \
    "the replicas left served them:$counts (sum $total)"
refused=$(grep -c "connect() failed (111: Connection refused) while connecting to upstream.*upstream: \"http://${ADDRS[$STOP]}" \
    "$TMP/nginx/error.log")
echo "# nginx tried the stopped replica $refused time(s) (connection refused) and left it out"

# ---------------------------------------------------------------- clean stop
for i in "${!PIDS[@]}"; do
    kill -TERM "${PIDS[$i]}"
done
allzero=0
for i in "${!PIDS[@]}"; do
    wait_for "${PIDS[$i]}" 40 || allzero=1
done
PIDS=()
check $allzero "the other replicas exit 0 on SIGTERM"
echo "# total $(elapsed) s"
finish
