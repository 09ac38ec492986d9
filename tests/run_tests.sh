#!/bin/sh
# run_tests.sh: run every cmocka binary and every tests/*.test.sh; print one summary line.
BUILD=${BUILD:-build}
pass=0; fail=0; failed=""
for t in "$BUILD"/tests/test_*; do
    [ -x "$t" ] || continue
    out=$("$t" 2>&1); rc=$?
    printf '%s\n' "$out" | grep -E '^\[ *(PASSED|FAILED|==========) *\]' | sed "s|^|$(basename "$t"): |"
    n=$(printf '%s\n' "$out" | sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' | awk '{s+=$1} END {print s+0}')
    f=$(printf '%s\n' "$out" | sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' | awk '{s+=$1} END {print s+0}')
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
    [ "$f" -gt 0 ] && { printf '%s\n' "$out" | grep -E 'FAILED|ERROR|Failure|error' | head -20; failed="$failed $(basename "$t")"; }
    pass=$((pass + n)); fail=$((fail + f))
done
# the shell tests, TEST_JOBS at a time (default: nproc; each works in its own temp dir or tree
# copy), reported in name order; the longest ones first so that the pool drains evenly
R=$(mktemp -d "${TMPDIR:-/tmp}/dt2_tests.XXXXXX") || exit 2
trap 'rm -rf "$R"' EXIT
export BUILD R
ls tests/*.test.sh 2>/dev/null | awk '{ w = 1 } /stable|interrupt|lock|progress|verdict_runs|sanitize|fuzz|figures|alloc/ { w = 0 } { print w "\t" $0 }' |
    sort -k1,1n -k2 | cut -f2 |
    xargs -P "${TEST_JOBS:-$(nproc 2>/dev/null || echo 2)}" -I{} sh -c 'n=$(basename "$1"); sh "$1" > "$R/$n.out" 2>&1; echo $? > "$R/$n.rc"' _ {}
for s in tests/*.test.sh; do
    [ -f "$s" ] || continue
    n=$(basename "$s")
    if [ "$(cat "$R/$n.rc" 2>/dev/null)" = 0 ]; then
        pass=$((pass + 1)); echo "$n: ok"
    else
        fail=$((fail + 1)); failed="$failed $n"
        tail -20 "$R/$n.out" 2>/dev/null
        echo "$n: FAILED"
    fi
done
[ -n "$failed" ] && echo "failed:$failed"
echo "tests: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
