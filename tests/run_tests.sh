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
for s in tests/*.test.sh; do
    [ -f "$s" ] || continue
    if out=$(BUILD="$BUILD" sh "$s" 2>&1); then
        pass=$((pass + 1)); echo "$(basename "$s"): ok"
    else
        fail=$((fail + 1)); failed="$failed $(basename "$s")"
        printf '%s\n' "$out" | tail -20
        echo "$(basename "$s"): FAILED"
    fi
done
[ -n "$failed" ] && echo "failed:$failed"
echo "tests: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
