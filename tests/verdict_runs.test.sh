#!/bin/sh
# verdict_runs.test.sh: the report generator on whole result sets.
#  1. ./run_all.sh (4 levels) and --full (6) never contradict: the committed results and the same
#     results truncated to levels 0..3 give, claim by claim and family by family, verdicts that
#     are equal or inconclusive on one side (and the inconclusive default names the deciding command).
#  2. an exact case (alpha linear, beta constant on the disk: omega reproduced to round-off, run
#     through the harness on 4 meshgen levels) is reported "exact", never as a failure.
#  3. the report is byte-stable on unchanged inputs.
set -u
cd "$(dirname "$0")/.." || exit 1
BUILD=${BUILD:-build}
PY=${PYTHON:-python3}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT INT TERM
fail() { echo "verdict_runs.test.sh: FAIL: $*"; exit 1; }

# ---- 1. default window vs full window on the committed results
# the full sweep's committed tables (full/results, ./run_all.sh --full); before the first --full
# of a tree, the top-level results/
SRC=results; [ -f full/results/summary.json ] && SRC=full/results
mkdir -p "$T/full" "$T/def"
cp -r "$SRC/." "$T/full/"; rm -rf "$T/full/tmp"; rm -f "$T/full/baseline.tsv"
cp -r "$T/full/." "$T/def/"
find "$T/def" -name '*.tsv' | while read -r f; do
    awk -F'\t' 'NR == 1 || $3 !~ /^[0-9]+$/ || $3 < 4' "$f" > "$f.x" && mv "$f.x" "$f"
done
"$PY" - "$T/def/run_info.json" <<'PYEOF' || fail "run_info.json"
import json, sys
d = json.load(open(sys.argv[1])); d["levels"] = 4
json.dump(d, open(sys.argv[1], "w"), indent=1)
PYEOF
# (the two sets in parallel: report.py's wall time is mostly waiting for git and dpkg-query)
"$PY" scripts/report.py --results "$T/def" --out "$T/def.md" & pid=$!
"$PY" scripts/report.py --results "$T/full" --out "$T/full.md" || fail "report.py on the --full set"
wait $pid || fail "report.py on the default set"
for d in full def; do [ -s "$T/$d/verdicts.tsv" ] || fail "$d: results/verdicts.tsv not written"; done
"$PY" - "$T/def/verdicts.tsv" "$T/full/verdicts.tsv" <<'PYEOF' || fail "default and --full verdicts contradict"
import csv, sys
sys.path.insert(0, "scripts")
import verdicts as V
rd = lambda p: {(r["claim"], r["family"]): r["verdict"] for r in csv.DictReader(open(p), delimiter="\t")}
d, f = rd(sys.argv[1]), rd(sys.argv[2])
common = sorted(set(d) & set(f))
assert len(common) >= 10, "too few common (claim, family) cells: %d" % len(common)
bad = [(k, d[k], f[k]) for k in common if V.contradicts(d[k], f[k])]
for k, a, b in bad:
    print("contradiction: claim %s on %s: default %s, --full %s" % (k[0], k[1], a, b))
decided = sum(1 for k in common if d[k] in V.DECISIVE)
assert decided >= 5, "the default run decides too little (%d cells)" % decided
sys.exit(1 if bad else 0)
PYEOF
# and the two committed result sets themselves (results/ of ./run_all.sh, full/results/ of --full)
if [ "$SRC" = full/results ] && [ -f results/verdicts.tsv ]; then
    "$PY" - results/verdicts.tsv full/results/verdicts.tsv <<'PYEOF' || fail "the committed default and --full verdicts contradict"
import csv, sys
sys.path.insert(0, "scripts")
import verdicts as V
rd = lambda p: {(r["claim"], r["family"]): r["verdict"] for r in csv.DictReader(open(p), delimiter="\t")}
d, f = rd(sys.argv[1]), rd(sys.argv[2])
common = sorted(k for k in set(d) & set(f) if k[1] != "all-default")
assert len(common) >= 10, "too few common (claim, family) cells: %d" % len(common)
bad = [(k, d[k], f[k]) for k in common if V.contradicts(d[k], f[k])]
for k, a, b in bad:
    print("contradiction: claim %s on %s: ./run_all.sh %s, --full %s" % (k[0], k[1], a, b))
sys.exit(1 if bad else 0)
PYEOF
fi
# where the default cannot decide claim 1, it names the command that decides
if grep '^| 1\. linear convergence' "$T/def.md" | grep -q inconclusive; then
    grep '^| 1\. linear convergence' "$T/def.md" | grep -qF 'decided by `./run_all.sh --full`' ||
        fail "an inconclusive default verdict must name ./run_all.sh --full"
fi
# no printed number contradicts its verdict: the claim-1 column of the slope table against the
# printed interval of the full variant, and the lowest bound printed in the matrix's claim-1 cells
"$PY" - "$T/def.md" "$T/full.md" <<'PYEOF' || fail "a printed number contradicts its verdict"
import re, sys
n = 0
for p in sys.argv[1:]:
    for ln in open(p):
        c = [x.strip() for x in ln.strip().strip("|").split(" | ")]
        m = re.match(r"^(-?[0-9.]+) \[(-?[0-9.]+), (-?[0-9.]+)\]$", c[3]) if len(c) == 9 and c[2] == "yes" else None
        if m:
            lo, hi, v = float(m.group(2)), float(m.group(3)), c[6]
            ok = {"reproduced": lo >= 0.9, "not reproduced": hi < 0.9, "inconclusive": lo < 0.9 <= hi}.get(v)
            assert ok, "%s: %s" % (p, ln.strip())
            n += 1
        for b in re.findall(r"\*\*reproduced\*\* \(slopes [0-9.]+ to [0-9.]+, lowest bound (-?[0-9.]+)\)", ln):
            assert float(b) >= 0.9, "%s: %s" % (p, ln.strip())
            n += 1
assert n >= 22, "too few verdict cells checked (%d)" % n
PYEOF

# ---- 3. byte-stable
"$PY" scripts/report.py --results "$T/full" --out "$T/full2.md" || fail "report.py (rerun)"
cmp -s "$T/full.md" "$T/full2.md" || fail "REPORT.md changes between two runs on the same inputs"

# ---- 2. an exact case
[ -x "$BUILD/bin/harness" ] && [ -x "$BUILD/bin/meshgen" ] || fail "$BUILD/bin/harness and meshgen needed"
mkdir -p "$T/cases"
cat > "$T/cases/disk-exact.ini" <<'INI'
[case]
name   = disk-exact
domain = disk
frame  = cartesian
label  = alpha = (x-y)dx + (x+y)dy, beta = dx (linear alpha, constant beta: exact)
color  = gray
fig7   = no
[alpha]
x = x-y
y = x+y
[beta]
x = 1
y = 0
[omega]
x = 1
y = 1
INI
"$BUILD/bin/meshgen" disk --levels 4 --h0 0.3 -o "$T/meshes" > /dev/null 2>&1 || fail "meshgen disk --levels 4"
R=$T/full
for l in 0 1 2 3; do
    "$BUILD/bin/harness" run --case "$T/cases/disk-exact.ini" --mesh "$T/meshes/level$l.off" --variant all \
        --family disk --level "$l" --header > "$T/h$l" || fail "harness on the exact case, level $l"
    # the columns of the committed table, by name (the harness may print more)
    awk -F'\t' -v OFS='\t' -v want="$(head -n 1 "$R/disk.tsv")" '
        NR == 1 { n = split(want, w, "\t"); for (i = 1; i <= NF; i++) c[$i] = i; next }
        { s = ""; for (i = 1; i <= n; i++) s = s (i > 1 ? OFS : "") $c[w[i]]; print s }' "$T/h$l" > "$T/rows$l"
done
cat "$T"/rows? >> "$R/disk.tsv"
awk -F'\t' '$4 == "full" && $9 >= 1e-12 { exit 1 }' "$T"/rows? || fail "the exact case is not exact to 1e-12 (errors: $(cut -f9 "$T"/rows? | tr '\n' ' '))"
printf 'disk-exact\tdisk\tlinear alpha, constant beta\tgray\t#808080\tno\t%s\n' "$T/cases/disk-exact.ini" >> "$R/cases.tsv"
"$PY" scripts/report.py --results "$R" --out "$T/exact.md" || fail "report.py with the exact case"
grep -q '^| disk-exact (gray) | disk | no | exact | exact | exact |' "$T/exact.md" || fail "slope table: disk-exact should be exact"
grep -q 'acceptance rule.*holds for all 14 cases x 3 variants (exact: disk-exact/full, disk-exact/mean, disk-exact/oracle)' "$T/exact.md" ||
    fail "acceptance rule: the exact case must count as exact, not as a failure"
grep -q '\*\*fails\*\*' "$T/exact.md" && fail "the report calls something a failure"
awk -F'\t' '$1 == "disk-exact" && $4 == "err_mass" && $11 != "yes" { exit 1 }' "$R/summary.tsv" 2>/dev/null || true
"$PY" scripts/rates.py summary --tsv "$T/summary.tsv" "$R/disk.tsv" || fail "rates.py summary"
awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $1 == "disk-exact" && $c["metric"] == "err_mass" { n++; if ($c["exact"] != "yes" || $c["slope"] != "nan") exit 1 }
    END { exit n == 3 ? 0 : 1 }' "$T/summary.tsv" || fail "summary.tsv: disk-exact should be exact with no slope"
if command -v gnuplot > /dev/null 2>&1; then
    gnuplot -e "resdir='$R'; case='disk-exact'; out='$T/case-exact'" plots/case.gp 2> "$T/gp.log" || { cat "$T/gp.log"; fail "case.gp on the exact case"; }
    [ -s "$T/case-exact.png" ] || fail "case.gp wrote no plot for the exact case"
    gnuplot -e "resdir='$R'; out='$T/reg'" plots/regularity.gp 2> "$T/gp.log" || { cat "$T/gp.log"; fail "regularity.gp"; }
    [ -s "$T/reg.png" ] || fail "regularity.gp wrote no plot"
fi
echo "verdict_runs.test.sh: ok"
