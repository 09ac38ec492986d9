#!/bin/sh
# cli_flags.test.sh: every entry point answers a bad flag with one message and exit 2 (usage),
# and a bad file with a message naming it and exit 1; nothing crashes (exit >= 128).
BUILD=${BUILD:-build}
B=$BUILD/bin
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
n=0; bad=0
check() {   # expected-status description command...
    want=$1; what=$2; shift 2
    "$@" > "$T/out" 2> "$T/err"; rc=$?
    n=$((n + 1))
    if [ "$rc" -ne "$want" ]; then
        echo "FAIL: $what: exit $rc, want $want: $(head -c 300 "$T/err")"; bad=1; return
    fi
    if [ ! -s "$T/err" ]; then echo "FAIL: $what: no message on stderr"; bad=1; return; fi
    if [ "$want" -eq 1 ] && [ "$(wc -l < "$T/err")" -ne 1 ]; then
        echo "FAIL: $what: want one line on stderr, got: $(cat "$T/err")"; bad=1; return
    fi
    if [ -n "${MUST:-}" ] && ! grep -q -- "$MUST" "$T/err"; then
        echo "FAIL: $what: message lacks '$MUST': $(head -1 "$T/err")"; bad=1; return
    fi
    echo "ok: $what: exit $rc: $(head -1 "$T/err" | cut -c1-120)"
    unset MUST
}
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > "$T/tri.off"
printf 'this is not a mesh\n' > "$T/junk.off"
check 2 "run_all.sh unknown flag" ./run_all.sh --bogus
check 2 "run_all.sh --jobs 0" ./run_all.sh --jobs 0
check 2 "run_all.sh --levels x" ./run_all.sh --levels x
check 2 "run_all.sh --jobs without value" ./run_all.sh --jobs
check 2 "apps.sh unknown flag" ./scripts/apps.sh --bogus
check 2 "harness unknown command" "$B/harness" frobnicate
check 2 "harness run unknown flag" "$B/harness" run --case cases/disk-pink.ini --mesh "$T/tri.off" --bogus
check 2 "harness run bad variant" "$B/harness" run --case cases/disk-pink.ini --mesh "$T/tri.off" --variant best
MUST=junk.off check 1 "harness run malformed mesh" "$B/harness" run --case cases/disk-pink.ini --mesh "$T/junk.off" --variant full
MUST=none.ini check 1 "harness run missing case" "$B/harness" run --case "$T/none.ini" --mesh "$T/tri.off" --variant full
check 2 "mesh-info unknown flag" "$B/mesh-info" --bogus "$T/tri.off"
MUST=junk.off check 1 "mesh-info malformed mesh" "$B/mesh-info" "$T/junk.off"
check 2 "bench-cov unknown flag" "$B/bench-cov" --bogus
check 2 "bench-cov --runs 0" "$B/bench-cov" --runs 0
MUST=junk.off check 1 "bench-cov malformed mesh" "$B/bench-cov" "$T/junk.off"
check 2 "bench-floor unknown flag" "$B/bench-floor" --bogus "$T/tri.off"
check 2 "bench-floor --runs 0" "$B/bench-floor" --runs 0 "$T/tri.off"
check 2 "bench-floor no mesh" "$B/bench-floor"
MUST=junk.off check 1 "bench-floor malformed mesh" "$B/bench-floor" "$T/junk.off"
check 2 "bench.sh unknown flag" ./scripts/bench.sh --bogus
MUST=none.off check 2 "bench.sh missing mesh" ./scripts/bench.sh "$T/none.off"
check 2 "meshgen unknown shape" "$B/meshgen" torus --h 0.1 -o "$T/x.off"
MUST="unknown command" check 2 "dt2-apps unknown command" "$B/dt2-apps" frobnicate
echo "cli_flags: $n checks"
exit $bad
