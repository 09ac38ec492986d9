#!/bin/sh
# history.test.sh (issue 12 item 7): scripts/history.py. Errors are exact: tonight's summary equal
# to the last night's history row passes, one err_finest changed in its last written digit is
# flagged, a new or vanished row is flagged. Timings get a noise model: a time inside the spread
# of 8 noisy nights is not flagged, one far above it is, a few nights are not judged at all, and
# --append adds tonight's timings.
set -u
cd "$(dirname "$0")/.." || exit 1
PY=${PYTHON:-python3}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "history.test.sh: FAIL: $*"; exit 1; }
# a summary with two cases, and its history row as rates.py history writes it
cat > "$T/summary.json" <<'JSON'
{"cases": {"a": {"family": "disk", "variants": {"full": {"err_mass": {"slope": 1.98761, "err_finest": 0.00123456789, "nv_finest": 6000, "nlevels": 4, "finest_k": 3, "h_finest": 0.02}}}},
           "b": {"family": "sphere", "variants": {"mean": {"err_mass": {"slope": 1.0, "err_finest": 0.5, "nv_finest": 9000, "nlevels": 4, "finest_k": 3, "h_finest": 0.03}}}}},
 "meta": {}}
JSON
H="date	commit	case	family	variant	metric	levels	finest_k	slope	err_finest	h_finest	nv_finest"
{ echo "$H"; printf '2026-01-01T00:00:00\tx\ta\tdisk\tfull\terr_mass\t4\t3\t1.9876\t1.234568e-03\t2e-02\t6000\n'
  printf '2026-01-01T00:00:00\tx\tb\tsphere\tmean\terr_mass\t4\t3\t1.0000\t5.000000e-01\t3e-02\t9000\n'; } > "$T/hist.tsv"
chk() { "$PY" scripts/history.py check --summary "$T/summary.json" "$@" > "$T/out" 2>&1; }
chk --history "$T/hist.tsv" --strict || { cat "$T/out"; fail "an unchanged summary was flagged"; }
grep -q "0 change(s)" "$T/out" || { cat "$T/out"; fail "no count line"; }
sed 's/1.234568e-03/1.234569e-03/' "$T/hist.tsv" > "$T/h2.tsv"
if chk --history "$T/h2.tsv" --strict; then cat "$T/out"; fail "a last-digit error change passed"; fi
grep -q "FLAG error: a disk full err_mass changed .*err_finest 1.234569e-03 -> 1.234568e-03" "$T/out" || { cat "$T/out"; fail "the change is not shown"; }
grep -v "	b	" "$T/hist.tsv" > "$T/h3.tsv"
chk --history "$T/h3.tsv" && grep -q "FLAG error: b sphere mean err_mass is new" "$T/out" || { cat "$T/out"; fail "a new row is not flagged"; }
# an older night with a different value does not count: only the last night is the reference
{ cat "$T/hist.tsv"; printf '2025-12-31T00:00:00\tx\ta\tdisk\tfull\terr_mass\t4\t3\t1.5\t9e-03\t2e-02\t6000\n'; } > "$T/h4.tsv"
chk --history "$T/h4.tsv" --strict || { cat "$T/out"; fail "an older night was taken as the reference"; }
echo "history.test.sh: errors exact"

# timings: 8 nights of a noisy 10 s sweep (spread ~0.4 s) and a steady 2 s apps stage
{ echo "date	commit	key	seconds"
  i=0; for x in 10.1 9.6 10.4 9.9 10.3 9.7 10.0 10.5; do i=$((i + 1))
      printf '2026-01-0%d\tx\tstage:sweep\t%s\n2026-01-0%d\tx\tstage:apps\t2.0\n' $i $x $i; done; } > "$T/th.tsv"
tj() { printf '{"stage_seconds": {"sweep": %s, "apps": %s}, "per_run": []}\n' "$1" "$2" > "$T/t.json"; }
tcheck() { chk --history "$T/hist.tsv" --timings "$T/t.json" --timing-history "$T/th.tsv" --strict "$@"; }
tj 10.9 2.1
tcheck || { cat "$T/out"; fail "a time inside the run-to-run spread was flagged"; }
tj 14.0 2.0
if tcheck; then cat "$T/out"; fail "a 40 % slower sweep was not flagged"; fi
grep -q "FLAG timing: stage:sweep slower: 14.00 s vs median 10.05 s" "$T/out" || { cat "$T/out"; fail "the slow stage is not shown with its numbers"; }
grep -q "stage:apps" "$T/out" && fail "the unchanged stage was flagged"
tj 10.0 9.0
if tcheck; then cat "$T/out"; fail "a 4.5x slower apps stage was not flagged"; fi
head -n 4 "$T/th.tsv" > "$T/th_short.tsv"
tj 30.0 9.0
chk --history "$T/hist.tsv" --timings "$T/t.json" --timing-history "$T/th_short.tsv" --strict ||
    { cat "$T/out"; fail "timings judged on too few nights"; }
tj 10.2 2.0
chk --history "$T/hist.tsv" --timings "$T/t.json" --timing-history "$T/th.tsv" --append --date 2026-01-09 --commit abc ||
    { cat "$T/out"; fail "--append failed"; }
[ "$(grep -c '^2026-01-09	abc	stage:' "$T/th.tsv")" -eq 2 ] || fail "--append did not add tonight's 2 stages"
ls "$T"/.*.tmp.* > /dev/null 2>&1 && fail "temp file left"
echo "history.test.sh: timing noise model ok"
