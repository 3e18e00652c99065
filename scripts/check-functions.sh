#!/bin/sh
# Fails when a function in the product's C code is longer than MAX lines
# (default 80) between its braces. The house style (clang-format, Linux
# braces) puts a function body's braces alone at column 0, so they are
# found without parsing C. Usage: scripts/check-functions.sh [MAX] FILE...
set -eu
max=80
case "${1:-}" in [0-9]*) max=$1; shift ;; esac
awk -v max="$max" '
    FNR == 1 { start = 0; prev = "" }
    /^\{$/ { start = FNR; name = prev; sub(/\(.*/, "", name); sub(/.*[ *]/, "", name) }
    /^\}/ && start {
        n = FNR - start - 1
        if (n > max) { printf "%s:%d: %s is %d lines (at most %d)\n", FILENAME, start, name, n, max; bad = 1 }
        start = 0
    }
    { if ($0 !~ /^[ \t]/ && $0 != "") prev = $0 }
    END { exit bad }
' "$@"
