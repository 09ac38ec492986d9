#!/bin/sh
# alloc_fail.test.sh: mesh build, covariant operator (+ Lie bracket), prepared operator, heat setup (+ one
# distance; alone and sharing factors between objects) with the n-th allocation failing, for
# every n up to their allocation count (the library's own and CHOLMOD's): each returns
# DT2_ERR_NOMEM (or succeeds when the failure is harmless, e.g. a shrinking realloc), under
# ASan + UBSan, with no leak (LeakSanitizer after each scenario's runs; on a leak the binary is
# rerun with --each, a check after every run, to name the allocation) and no crash.
# Single-threaded so that the count is deterministic.
BUILD=${BUILD:-build}
X=$BUILD/asan/bin/alloc_fail
[ -x "$X" ] || { echo "missing $X (make $X)"; exit 1; }
export OMP_NUM_THREADS=1 ASAN_OPTIONS=detect_leaks=1
out=$("$X" 2>&1); rc=$?
printf '%s\n' "$out"
if printf '%s\n' "$out" | grep -q -- "--each names it"; then
    echo "alloc_fail.test.sh: rerunning with a leak check after every run"
    # the first leaking run (each later check reports the earlier leaks again)
    "$X" --each 2>/dev/null | grep -m 1 'failing leaks'
fi
exit $rc
