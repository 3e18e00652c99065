#!/bin/sh
# tests/bench/run.sh -- `make bench`: the core's benchmark (issue 2 §6) and the
# HTTP service's (issue 3 §8). Writes nothing into the tree: every file lives in
# one mktemp -d folder under /tmp, removed on exit.
#
# Core: generated bumpy disk patches (~10k, 100k, 1M vertices, radial unit
# field; add 4000000 to BENCH_SIZES for 4M) and the shared meshes (radial unit
# field generated here), each run through the whole CLI (--scheme clamped,
# --grid 256x256, --out-json) several times after one warm-up run; the
# warm-up's beta_max median m sets beta = BENCH_BETA_FACTOR * m, so a good
# share of vertices is clamped. Prints medians of the wall time, of every
# timing_ms stage, of read/write (= wall - total, per run) and of the peak RSS.
# In the same run, interleaved: the "before" CLI (the BENCH_BEFORE_REF
# branch, main by default, built from `git archive` into the bench folder)
# and CGAL 5.5's mean-value parameterization onto the square
# (build/bench/cgal_bench, built by make bench when libcgal-dev and
# libeigen3-dev are installed; once per mesh, at most BENCH_CGAL_TIMEOUT s).
# Solve paths: build/bench/solver_bench on the 100k (and 1M) disk: every
# solver forced, serial and on two threads, and a 6-value beta sweep through
# one plan against 6 separate requests.
# HTTP: anisoparamd on an ephemeral port; wrk, 16 connections for 10 s, POST
# /v1/parameterize?grid=32x32 with bunny_patch_2k.obj as a raw OBJ body; then
# one 100k-vertex request by curl (median of several) against the CLI on the
# same mesh and options.
#
# Environment: BUILD (build), AP_MESHES (tests/data/meshes), BENCH_SIZES
# ("10000 100000 1000000"), BENCH_RUNS (5), BENCH_RUNS_LARGE (3, for
# >= 500k vertices), BENCH_HTTP_RUNS (7, the 100k requests and CLI runs,
# interleaved), BENCH_BETA_FACTOR (10), BENCH_WRK_SECONDS (10),
# BENCH_WRK_THREADS (2), BENCH_BEFORE_REF (main; "none" skips the column),
# BENCH_CGAL_TIMEOUT (900), BENCH_SOLVER_SIZES ("100000 1000000"; "" skips),
# BENCH_EXTRAS (1; 0 skips the field and approximation benches, field.sh and
# auto.sh).

BUILD=${BUILD:-build}
root=$(cd "$(dirname "$0")/../.." && pwd)
MESHES=${AP_MESHES:-$root/tests/data/meshes}
SIZES=${BENCH_SIZES:-"10000 100000 1000000"}
RUNS=${BENCH_RUNS:-5}
RUNS_LARGE=${BENCH_RUNS_LARGE:-3}
HTTP_RUNS=${BENCH_HTTP_RUNS:-7}
BETA_FACTOR=${BENCH_BETA_FACTOR:-10}
WRK_SECONDS=${BENCH_WRK_SECONDS:-10}
WRK_THREADS=${BENCH_WRK_THREADS:-2}
GRID=256x256
BEFORE_REF=${BENCH_BEFORE_REF:-main}
CGAL_TIMEOUT=${BENCH_CGAL_TIMEOUT:-900}
SOLVER_SIZES=${BENCH_SOLVER_SIZES-"100000 1000000"}

CLI=$BUILD/anisoparam
DAEMON=$BUILD/anisoparamd
PEAK=$BUILD/bench/peak_rss
JGET=$BUILD/bench/json_get
GEN=$BUILD/bench/gen_mesh
CGAL=$BUILD/bench/cgal_bench
SOLVERB=$BUILD/bench/solver_bench

for tool in "$CLI" "$PEAK" "$JGET" "$GEN"; do
    if [ ! -x "$tool" ]; then
        echo "bench: $tool is missing (run it through 'make bench')" >&2
        exit 1
    fi
done
# Absolute paths: the tools are run from any folder.
abs() { case $1 in /*) echo "$1" ;; *) echo "$(pwd)/$1" ;; esac; }
CLI=$(abs "$CLI"); DAEMON=$(abs "$DAEMON"); PEAK=$(abs "$PEAK")
JGET=$(abs "$JGET"); GEN=$(abs "$GEN"); CGAL=$(abs "$CGAL"); SOLVERB=$(abs "$SOLVERB")

tmp=$(mktemp -d /tmp/anisoparam-bench.XXXXXX) || exit 1
daemon_pid=
cleanup() {
    if [ -n "$daemon_pid" ]; then
        kill -TERM "$daemon_pid" 2>/dev/null
        wait "$daemon_pid" 2>/dev/null
    fi
    rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

failed=0
started=$(date +%s)

# median: one number per line on stdin -> the median (NA if none).
median() {
    sort -g | awk '{ a[NR] = $1 }
        END { if (NR == 0) print "NA";
              else if (NR % 2) print a[(NR + 1) / 2];
              else printf "%.6g\n", (a[NR / 2] + a[NR / 2 + 1]) / 2 }'
}
# field NAME REPORTLINE -> the value of NAME=... in a peak_rss report line.
field() { echo "$2" | sed -n "s/.*$1=\([^ ]*\).*/\1/p"; }
# calc EXPR -> awk's value of EXPR, printed with %.6g (NA in, NA out).
calc() {
    case $1 in *NA*) echo NA; return ;; esac
    awk "BEGIN { printf \"%.6g\\n\", $1 }"
}
# verdict VALUE LIMIT -> PASS if VALUE <= LIMIT, MISS otherwise (or no data).
verdict() {
    case "$1$2" in *NA*|"") echo "NO DATA (not run or failed)"; return ;; esac
    awk "BEGIN { print (($1) <= ($2)) ? \"PASS\" : \"MISS\" }"
}
verdict_ge() {
    case "$1$2" in *NA*|"") echo "NO DATA (not run or failed)"; return ;; esac
    awk "BEGIN { print (($1) >= ($2)) ? \"PASS\" : \"MISS\" }"
}

# ---------------------------------------------------------------- inputs
echo "== bench inputs (in $tmp)"
mesh_list=
for n in $SIZES; do
    name="disk_$n"
    if ! "$GEN" disk "$n" "$tmp/$name.obj" "$tmp/$name.dirs"; then
        echo "bench: gen_mesh disk $n failed" >&2
        failed=1
        continue
    fi
    mesh_list="$mesh_list $name"
done
for f in "$MESHES"/*.obj; do
    [ -f "$f" ] || continue
    name=$(basename "$f" .obj)
    cp "$f" "$tmp/$name.obj"
    if ! "$GEN" radial "$tmp/$name.obj" "$tmp/$name.dirs"; then
        echo "bench: gen_mesh radial $f failed" >&2
        failed=1
        continue
    fi
    mesh_list="$mesh_list $name"
done
[ -f "$MESHES/bunny_patch_2k.obj" ] || echo "bench: no test meshes in $MESHES (set AP_MESHES)"

# ---------------------------------------------------------------- before
BEFORE=
if [ "$BEFORE_REF" != none ]; then
    mkdir -p "$tmp/before"
    if git -C "$root" archive "$BEFORE_REF" 2>"$tmp/before.log" | tar -x -C "$tmp/before" &&
        make -C "$tmp/before" -j2 BUILD=build build/anisoparam >>"$tmp/before.log" 2>&1; then
        BEFORE=$tmp/before/build/anisoparam
        echo "== before: $BEFORE_REF ($(git -C "$root" rev-parse --short "$BEFORE_REF")) built in $tmp/before"
    else
        echo "bench: could not build $BEFORE_REF for the before column:" >&2
        tail -5 "$tmp/before.log" >&2
    fi
fi
[ -x "$CGAL" ] || echo "== CGAL column skipped: $CGAL is not built (scripts/install-deps.sh --bench, then make bench)"

# ---------------------------------------------------------------- core
# run_cli NAME MESH DIRS BETA [CLI SUFFIX] -> runs a CLI once under peak_rss,
# appends a line "wall rss validate weights solve remesh total cpu field approx" to
# $tmp/NAME.runs (NAME.SUFFIX.runs for another CLI).
run_cli() {
    rm -f "$tmp/out.json"
    runs_file="$tmp/$1${6:+.$6}.runs"
    if ! "$PEAK" "$tmp/rep" "${5:-$CLI}" --scheme clamped --beta "$4" --directions "$3" \
        --grid "$GRID" --out-json "$tmp/out.json" "$2" >"$tmp/cli.log" 2>&1; then
        echo "bench: CLI failed on $1:" >&2
        cat "$tmp/cli.log" >&2
        return 1
    fi
    rep=$(cat "$tmp/rep")
    t=$("$JGET" "$tmp/out.json" timing_ms.validate timing_ms.weights timing_ms.solve \
        timing_ms.remesh timing_ms.total | tr '\n' ' ')
    t2=$("$JGET" "$tmp/out.json" timing_ms.field timing_ms.approximation | tr '\n' ' ')
    echo "$(field wall_ms "$rep") $(field rss_kb "$rep") $t $(field cpu_ms "$rep") $t2" >>"$runs_file"
}

# run_cgal NAME MESH -> one CGAL run under peak_rss: "wall rss read param" in NAME.cgal.
run_cgal() {
    [ -x "$CGAL" ] || return 0
    if "$PEAK" "$tmp/rep" timeout "$CGAL_TIMEOUT" "$CGAL" "$2" >"$tmp/cgal.out" 2>&1; then
        rep=$(cat "$tmp/rep")
        line=$(grep '^cgal ' "$tmp/cgal.out")
        echo "$(field wall_ms "$rep") $(field rss_kb "$rep") $(field read_ms "$line") \
$(field param_ms "$line")" >"$tmp/$1.cgal"
    else
        echo "bench: CGAL failed or timed out (${CGAL_TIMEOUT} s) on $1: $(tail -1 "$tmp/cgal.out")" >&2
    fi
}

col() { awk -v c="$1" '{ print $c }' "$2" | median; }
# daemon_cpu_ms -> user + system CPU of the daemon so far, in ms.
daemon_cpu_ms() {
    awk -v t="$(getconf CLK_TCK)" '{ print ($14 + $15) * 1000 / t }' "/proc/$daemon_pid/stat"
}

echo "== core: CLI --scheme clamped --grid $GRID --directions (radial, unit) --beta" \
    "$BETA_FACTOR x median beta_max"
echo "   medians in ms (wall_min: the fastest run): wall and CPU (user+sys) of the whole CLI run,"
echo "   read+wr = wall - total,"
echo "   stages from timing_ms; clamp% = clamped / interior; peak RSS in MB (1e6 bytes)"
echo "   load average before: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)"
printf '%-16s %8s %9s %6s %4s %9s %9s %9s %8s %7s %8s %8s %8s %8s %7s %9s %7s %7s\n' \
    mesh vertices beta clamp% runs wall wall_min cpu read+wr field validate weights solve remesh \
    approx total peakMB flipped
solver=
for name in $mesh_list; do
    mesh="$tmp/$name.obj"
    dirs="$tmp/$name.dirs"
    nv=$(grep -c '^v ' "$mesh")
    runs=$RUNS
    [ "$nv" -ge 500000 ] && runs=$RUNS_LARGE
    # Warm-up (page cache, and the beta_max statistics that choose beta).
    if ! "$CLI" --scheme clamped --beta 0 --directions "$dirs" --out-json "$tmp/probe.json" \
        "$mesh" >"$tmp/cli.log" 2>&1; then
        echo "bench: CLI failed on $name:" >&2
        cat "$tmp/cli.log" >&2
        failed=1
        continue
    fi
    bmed=$("$JGET" "$tmp/probe.json" beta_max.median)
    beta=$(calc "$BETA_FACTOR * $bmed")
    case $beta in NA|0) beta=1 ;; esac
    echo "$beta" >"$tmp/$name.beta"
    rm -f "$tmp/$name.runs" "$tmp/$name.before.runs"
    ok=1
    i=0
    while [ $i -lt "$runs" ]; do
        run_cli "$name" "$mesh" "$dirs" "$beta" || { ok=0; break; }
        [ -z "$BEFORE" ] || run_cli "$name" "$mesh" "$dirs" "$beta" "$BEFORE" before || true
        i=$((i + 1))
    done
    run_cgal "$name" "$mesh"
    if [ $ok -eq 0 ]; then
        failed=1
        continue
    fi
    # shellcheck disable=SC2046 # three numbers, split on purpose
    set -- $("$JGET" "$tmp/out.json" beta_max.clamped mesh.interior validity.flipped) NA NA NA
    clamp_pct=$(calc "100 * $1 / $2")
    [ "$clamp_pct" = NA ] || clamp_pct=$(printf '%.1f' "$clamp_pct")
    flipped=$3
    [ -n "$solver" ] || solver=$("$JGET" "$tmp/out.json" solver.name)
    wall=$(col 1 "$tmp/$name.runs")
    rss_mb=$(awk '{ print $2 * 1024 / 1e6 }' "$tmp/$name.runs" | median)
    io=$(awk '{ print $1 - $7 }' "$tmp/$name.runs" | median)
    echo "$name $nv $wall $rss_mb" >>"$tmp/core.summary"
    printf '%-16s %8s %9.4g %6s %4s %9.1f %9.1f %9.1f %8.1f %7.1f %8.1f %8.1f %8.1f %8.1f %7.1f %9.1f %7.0f %7s\n' \
        "$name" "$nv" "$beta" "$clamp_pct" "$runs" "$wall" \
        "$(awk '{ print $1 }' "$tmp/$name.runs" | sort -g | head -1)" "$(col 8 "$tmp/$name.runs")" "$io" \
        "$(col 9 "$tmp/$name.runs")" "$(col 3 "$tmp/$name.runs")" "$(col 4 "$tmp/$name.runs")" \
        "$(col 5 "$tmp/$name.runs")" "$(col 6 "$tmp/$name.runs")" "$(col 10 "$tmp/$name.runs")" \
        "$(col 7 "$tmp/$name.runs")" "$rss_mb" "$flipped"
done

[ -n "$solver" ] && echo "   solver: $solver"

if [ -n "$BEFORE" ]; then
    echo
    echo "== before ($BEFORE_REF): the same runs, interleaved with the ones above (medians, ms)"
    printf '%-16s %9s %9s %8s %7s %8s %8s %8s %8s %7s %9s %7s\n' mesh wall cpu read+wr field \
        validate weights solve remesh approx total peakMB
    for name in $mesh_list; do
        f="$tmp/$name.before.runs"
        [ -f "$f" ] || continue
        printf '%-16s %9.1f %9.1f %8.1f %7s %8.1f %8.1f %8.1f %8.1f %7s %9.1f %7.0f\n' "$name" \
            "$(col 1 "$f")" "$(col 8 "$f")" "$(awk '{ print $1 - $7 }' "$f" | median)" \
            "$(col 9 "$f")" "$(col 3 "$f")" "$(col 4 "$f")" "$(col 5 "$f")" "$(col 6 "$f")" \
            "$(col 10 "$f")" "$(col 7 "$f")" "$(awk '{ print $2 * 1024 / 1e6 }' "$f" | median)"
    done
fi

echo
echo "== current vs before ($BEFORE_REF) vs CGAL 5.5 MVC onto the square (same meshes, same run)"
echo "   wall ms: medians (CGAL: one run, its own read + parameterize; no grid, no JSON);"
echo "   peak RSS MB; speedup = before / current, CGAL x = CGAL / current"
printf '%-16s %8s %10s %10s %8s %9s %9s %10s %9s %9s %8s\n' mesh vertices current before \
    speedup curMB beforeMB CGAL CGALparam CGALMB "CGAL x"
for name in $mesh_list; do
    [ -f "$tmp/$name.runs" ] || continue
    nv=$(grep -c '^v ' "$tmp/$name.obj")
    cur=$(col 1 "$tmp/$name.runs")
    cur_mb=$(awk '{ print $2 * 1024 / 1e6 }' "$tmp/$name.runs" | median)
    bef=NA; bef_mb=NA; cg=NA; cg_param=NA; cg_mb=NA
    if [ -f "$tmp/$name.before.runs" ]; then
        bef=$(col 1 "$tmp/$name.before.runs")
        bef_mb=$(awk '{ print $2 * 1024 / 1e6 }' "$tmp/$name.before.runs" | median)
    fi
    if [ -f "$tmp/$name.cgal" ]; then
        # shellcheck disable=SC2046 # four numbers, split on purpose
        set -- $(cat "$tmp/$name.cgal")
        cg=$1; cg_mb=$(calc "$2 * 1024 / 1e6"); cg_param=$4
    fi
    echo "$name $cur $bef $cg" >>"$tmp/compare.summary"
    printf '%-16s %8s %10.1f %10s %8s %9.0f %9s %10s %9s %9s %8s\n' "$name" "$nv" "$cur" "$bef" \
        "$(calc "$bef / $cur")" "$cur_mb" "$bef_mb" "$cg" "$cg_param" "$cg_mb" "$(calc "$cg / $cur")"
done

# ---------------------------------------------------------------- solve paths
if [ -n "$SOLVER_SIZES" ] && [ -x "$SOLVERB" ]; then
    echo
    echo "== solve paths (build/bench/solver_bench: every solver forced; ms; max|duv| vs UMFPACK)"
    for n in $SOLVER_SIZES; do
        [ -f "$tmp/disk_$n.obj" ] || continue
        OPENBLAS_NUM_THREADS=1 "$SOLVERB" "$tmp/disk_$n.obj" "$tmp/disk_$n.dirs" x"$BETA_FACTOR" \
            || failed=1
    done
fi

core_get() { # core_get NAME COLUMN(3 wall ms, 4 RSS MB)
    [ -f "$tmp/core.summary" ] || { echo NA; return; }
    v=$(awk -v n="$1" -v c="$2" '$1 == n { print $c }' "$tmp/core.summary")
    echo "${v:-NA}"
}

# ---------------------------------------------------------------- HTTP
http_rps=NA; http_p50=NA; http_p99=NA; http_non2xx=NA; http_sockerr=NA
raw_http=NA; raw_cli=NA; mp_http=NA; mp_cli=NA
http_note=
echo
if [ ! -x "$DAEMON" ]; then
    http_note="$BUILD/anisoparamd is not built (issue 3's daemon)"
    echo "== HTTP bench skipped: $http_note"
else
    echo "== HTTP: anisoparamd --port 0"
    "$DAEMON" --bind 127.0.0.1 --port 0 >"$tmp/daemon.out" 2>"$tmp/daemon.err" &
    daemon_pid=$!
    url=
    i=0
    while [ $i -lt 100 ]; do
        url=$(sed -n 's/.*listening on \(http:\/\/[^ ]*\).*/\1/p' "$tmp/daemon.err" | head -1)
        [ -n "$url" ] && break
        kill -0 "$daemon_pid" 2>/dev/null || break
        sleep 0.1
        i=$((i + 1))
    done
    if [ -z "$url" ]; then
        http_note="failed: the daemon printed no 'listening on http://ADDR:PORT' line"
        echo "bench: $http_note; its stderr:" >&2
        cat "$tmp/daemon.err" >&2
        failed=1
    else
        echo "daemon at $url"
        small="$tmp/bunny_patch_2k.obj"
        [ -f "$small" ] || small="$tmp/disk_1000.obj"
        [ -f "$small" ] || "$GEN" disk 1000 "$small" "$tmp/disk_1000.dirs"
        code=$(curl -s -o "$tmp/small.json" -w '%{http_code}' -H 'Content-Type: model/obj' \
            -H 'Expect:' --data-binary @"$small" "$url/v1/parameterize?grid=32x32")
        if [ "$code" != 200 ]; then
            echo "bench: a single small POST answered $code:" >&2
            head -c 600 "$tmp/small.json" >&2
            echo >&2
        fi
        cat >"$tmp/post.lua" <<EOF
local f = assert(io.open("$small", "rb"))
wrk.method = "POST"
wrk.body = f:read("*a")
f:close()
wrk.headers["Content-Type"] = "model/obj"
function done(summary, latency, requests)
    local e = summary.errors
    io.write(string.format(
        "BENCH requests=%.0f duration_us=%.0f p50_us=%.0f p99_us=%.0f status=%.0f connect=%.0f read=%.0f write=%.0f timeout=%.0f\n",
        summary.requests, summary.duration, latency:percentile(50), latency:percentile(99),
        e.status, e.connect, e.read, e.write, e.timeout))
end
EOF
        echo "wrk -t$WRK_THREADS -c16 -d${WRK_SECONDS}s, POST /v1/parameterize?grid=32x32," \
            "$(basename "$small") as model/obj"
        wrk -t"$WRK_THREADS" -c16 -d"${WRK_SECONDS}s" --latency -s "$tmp/post.lua" \
            "$url/v1/parameterize?grid=32x32" >"$tmp/wrk.out" 2>&1
        line=$(grep '^BENCH ' "$tmp/wrk.out")
        if [ -z "$line" ]; then
            echo "bench: wrk gave no result:" >&2
            cat "$tmp/wrk.out" >&2
            failed=1
        else
            http_rps=$(calc "$(field requests "$line") / ($(field duration_us "$line") / 1e6)")
            http_p50=$(calc "$(field p50_us "$line") / 1000")
            http_p99=$(calc "$(field p99_us "$line") / 1000")
            http_non2xx=$(field status "$line")
            http_sockerr=$(calc "$(field connect "$line") + $(field read "$line") + \
$(field write "$line") + $(field timeout "$line")")
            printf '  requests/s %s   latency p50 %s ms   p99 %s ms   non-2xx %s   socket errors %s\n' \
                "$http_rps" "$http_p50" "$http_p99" "$http_non2xx" "$http_sockerr"
        fi
        # The same without the approximation section, and the daemon's CPU
        # per request for both (the load-independent figure).
        for q in grid=32x32 "grid=32x32&approximation=false"; do
            c0=$(daemon_cpu_ms)
            wrk -t"$WRK_THREADS" -c16 -d"${WRK_SECONDS}s" -s "$tmp/post.lua" \
                "$url/v1/parameterize?$q" >"$tmp/wrk2.out" 2>&1
            c1=$(daemon_cpu_ms)
            line=$(grep '^BENCH ' "$tmp/wrk2.out")
            [ -n "$line" ] || continue
            printf '  %s: requests/s %s, daemon CPU %s ms a request\n' "$q" \
                "$(calc "$(field requests "$line") / ($(field duration_us "$line") / 1e6)")" \
                "$(calc "($c1 - $c0) / $(field requests "$line")")"
        done

        # One 100k request end to end (curl, response to a file) vs the CLI.
        big=disk_100000
        if [ ! -f "$tmp/$big.obj" ]; then
            "$GEN" disk 100000 "$tmp/$big.obj" "$tmp/$big.dirs" || failed=1
        fi
        bbeta=1
        [ -f "$tmp/$big.beta" ] && bbeta=$(cat "$tmp/$big.beta")
        rm -f "$tmp/raw_http" "$tmp/raw_cli" "$tmp/mp_http" "$tmp/mp_cli"
        i=0
        while [ $i -lt "$HTTP_RUNS" ]; do
            # raw OBJ body, query parameters: no field, so the CLI runs without one too
            code=$("$PEAK" "$tmp/rep" curl -s -o "$tmp/big.json" -w '%{http_code}' -H 'Expect:' \
                -H 'Content-Type: model/obj' --data-binary @"$tmp/$big.obj" \
                "$url/v1/parameterize?scheme=clamped&grid=$GRID")
            if [ "$code" = 200 ]; then
                field wall_ms "$(cat "$tmp/rep")" >>"$tmp/raw_http"
            else
                echo "bench: 100k raw OBJ request answered $code" >&2
                head -c 600 "$tmp/big.json" >&2; echo >&2
            fi
            "$PEAK" "$tmp/rep" "$CLI" --scheme clamped --grid "$GRID" \
                --out-json "$tmp/big_cli.json" "$tmp/$big.obj" >/dev/null 2>&1 &&
                field wall_ms "$(cat "$tmp/rep")" >>"$tmp/raw_cli"
            # multipart with the radial field and beta, as curl -F sends it
            code=$("$PEAK" "$tmp/rep" curl -s -o "$tmp/big.json" -w '%{http_code}' -H 'Expect:' \
                -F mesh=@"$tmp/$big.obj" -F directions=@"$tmp/$big.dirs" -F scheme=clamped \
                -F beta="$bbeta" -F grid="$GRID" "$url/v1/parameterize")
            if [ "$code" = 200 ]; then
                field wall_ms "$(cat "$tmp/rep")" >>"$tmp/mp_http"
            else
                echo "bench: 100k multipart request answered $code" >&2
                head -c 600 "$tmp/big.json" >&2; echo >&2
            fi
            "$PEAK" "$tmp/rep" "$CLI" --scheme clamped --beta "$bbeta" --directions \
                "$tmp/$big.dirs" --grid "$GRID" --out-json "$tmp/big_cli.json" \
                "$tmp/$big.obj" >/dev/null 2>&1 &&
                field wall_ms "$(cat "$tmp/rep")" >>"$tmp/mp_cli"
            i=$((i + 1))
        done
        for v in raw_http raw_cli mp_http mp_cli; do
            [ -f "$tmp/$v" ] && eval "$v=\$(median <\"\$tmp/\$v\")"
        done
        fastest() { if [ -f "$tmp/$1" ]; then sort -g "$tmp/$1" | head -1; else echo NA; fi; }
        printf '  100k raw OBJ, grid %s: HTTP %s ms, CLI %s ms (medians of %s; fastest %s / %s)\n' \
            "$GRID" "$raw_http" "$raw_cli" "$HTTP_RUNS" "$(fastest raw_http)" "$(fastest raw_cli)"
        printf '  100k multipart + field, beta %s: HTTP %s ms, CLI %s ms (fastest %s / %s)\n' \
            "$bbeta" "$mp_http" "$mp_cli" "$(fastest mp_http)" "$(fastest mp_cli)"
    fi
    kill -TERM "$daemon_pid" 2>/dev/null
    wait "$daemon_pid"
    drc=$?
    daemon_pid=
    [ "$drc" -eq 0 ] || echo "bench: anisoparamd exited $drc after SIGTERM" >&2
fi

if [ "${BENCH_EXTRAS:-1}" != 0 ]; then
    . "$root/tests/bench/field.sh"
    # issue 10: approximation figures and the auto search
    sh "$root/tests/bench/auto.sh" || failed=1
fi

# ---------------------------------------------------------------- summary
w100k=$(core_get disk_100000 3)
w1m=$(core_get disk_1000000 3)
r1m=$(core_get disk_1000000 4)
raw_ratio=$(calc "$raw_http / $raw_cli")
mp_ratio=$(calc "$mp_http / $mp_cli")
errs=$(calc "$http_non2xx + $http_sockerr")
echo
echo "== summary ($(nproc) cores, load average now $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null);" \
    "bench took $(($(date +%s) - started)) s)"
printf '%-44s %14s %12s  %s\n' target measured limit verdict
row() { printf '%-44s %14s %12s  %s\n' "$1" "$2" "$3" "$4"; }
row "CLI 100k vertices, wall (ms)" "$w100k" "<= 350" "$(verdict "$w100k" 350)"
row "CLI 1M vertices, wall (ms)" "$w1m" "<= 5000" "$(verdict "$w1m" 5000)"
row "CLI 1M vertices, peak RSS (MB)" "$r1m" "<= 1500" "$(verdict "$r1m" 1500)"
for n in disk_10000 disk_100000 disk_1000000 disk_4000000; do
    [ -f "$tmp/compare.summary" ] || break
    # shellcheck disable=SC2046 # four fields, split on purpose
    set -- $(awk -v n="$n" '$1 == n' "$tmp/compare.summary") NA NA NA NA
    [ "$1" = "$n" ] || continue
    row "CGAL / CLI wall, $n (ratio)" "$(calc "$4 / $2")" ">= 10" "$(verdict_ge "$(calc "$4 / $2")" 10)"
done
if [ -n "$http_note" ]; then
    row "HTTP (all)" "-" "-" "SKIP: $http_note"
else
    row "HTTP 1k mesh, requests/s (16 conns)" "$http_rps" ">= 1500" "$(verdict_ge "$http_rps" 1500)"
    row "HTTP 1k mesh, latency p50 / p99 (ms)" "$http_p50 / $http_p99" "-" "-"
    row "HTTP 1k mesh, non-2xx + socket errors" "$errs" "0" "$(verdict "$errs" 0)"
    row "HTTP/CLI 100k raw OBJ (ratio)" "$raw_ratio" "<= 1.3" "$(verdict "$raw_ratio" 1.3)"
    row "HTTP/CLI 100k multipart+field (ratio)" "$mp_ratio" "<= 1.3" "$(verdict "$mp_ratio" 1.3)"
fi
exit $failed
