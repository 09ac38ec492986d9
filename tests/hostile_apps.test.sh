#!/bin/sh
# hostile_apps.test.sh: issue 10 items 2 and 7: dt2-apps refuses nonsense options, impossible
# domains and NaN results with ONE line and a non-zero exit (never a hang, a disk fill or -nan rows).
BUILD=${BUILD:-build}
A=$BUILD/bin/dt2-apps
PM=$BUILD/bin/param-mesh
T=${TMPDIR:-/tmp}/dt2_hostile_apps.$$
D=harness/tests/data/disk_h0.3.off
fail=0
trap 'rm -f "$T".*' EXIT
[ -x "$A" ] && [ -x "$PM" ] || { echo "missing $A or $PM"; exit 1; }
bad() { echo "FAIL: $*"; fail=1; }
# refuse WANT_RC WHAT ARGS...: exit WANT_RC, exactly one line on stderr, within 20 s
refuse() {
    want=$1; what=$2; shift 2
    timeout 20 "$A" "$@" >"$T.out" 2>"$T.err"; rc=$?
    n=$(wc -l < "$T.err")
    if [ "$rc" -ne "$want" ] || [ "$n" -ne 1 ]; then
        bad "$what: want exit $want and one line, got exit $rc and $n lines: $(head -c 300 "$T.err")"
    elif grep -qi 'nan' "$T.out"; then
        bad "$what: NaN in the output"
    fi
}
"$PM" torus --nu 12 --nv 6 --R 1 --r 0.4 -o "$T.torus.off" || bad "param-mesh torus"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > "$T.tri.off"

# item 7: numeric options range-checked, integers parsed as integers
refuse 2 "--source -2" heat --mesh "$D" --iso --source -2
refuse 2 "--source 1e30 (float-to-int UB)" heat --mesh "$D" --iso --source 1e30
refuse 2 "--source 1.7" heat --mesh "$D" --iso --source 1.7
refuse 2 "--nsrc 0" heat --mesh "$D" --iso --nsrc 0
refuse 1 "--nsrc 100000 on a small mesh" heat --mesh "$D" --iso --nsrc 100000
refuse 2 "--ratio 1e300" heat --mesh "$D" --ratio 1e300
refuse 2 "--ratio nan" heat --mesh "$D" --ratio nan
refuse 2 "--ratio -1" heat --mesh "$D" --ratio -1
refuse 2 "--tscale 0" heat --mesh "$D" --iso --tscale 0
refuse 2 "--tscale inf" heat --mesh "$D" --iso --tscale inf
refuse 2 "--tensor 1e300,0,1" heat --mesh "$D" --tensor 1e300,0,1
refuse 2 "--tensor 1,0" heat --mesh "$D" --tensor 1,0
refuse 2 "--angle 1e9" heat --mesh "$D" --ratio 0.5 --angle 1e9
refuse 2 "--level -1" heat --mesh "$D" --iso --level -1
refuse 2 "--wscale 1e300" poisson --mesh "$D" --case kbar --wscale 1e300
# bracket: torus parameters and the torus domain
refuse 2 "bracket --r 0" bracket --mesh "$T.torus.off" --r 0
refuse 2 "bracket --r 2 --R 1" bracket --mesh "$T.torus.off" --r 2
refuse 2 "bracket --zamp 1e300" bracket --mesh "$T.torus.off" --zamp 1e300
refuse 2 "bracket --zamp 0" bracket --mesh "$T.torus.off" --zamp 0
refuse 1 "bracket on a disk mesh" bracket --mesh "$D"
refuse 1 "bracket with the wrong --r" bracket --mesh "$T.torus.off" --r 0.3
# --exact domain checks
refuse 1 "heat --exact sphere on a disk" heat --mesh "$D" --iso --exact sphere
refuse 1 "heat --exact plane on a torus" heat --mesh "$T.torus.off" --iso --exact plane
# poisson on one triangle: every vertex is Dirichlet data
refuse 1 "poisson on one triangle" poisson --mesh "$T.tri.off" --case const

# item 2: --contour-step 1e-12 used to write 1.46 GB in 60 s and never end
refuse 1 "--contour-step 1e-12" heat --mesh "$D" --iso --contour-out "$T.seg" --contour-step 1e-12
[ -e "$T.seg" ] && bad "--contour-step 1e-12 left $T.seg ($(wc -c < "$T.seg") bytes)"
refuse 2 "--contour-step -1" heat --mesh "$D" --iso --contour-out "$T.seg" --contour-step -1

# the sane runs still work (and their rows are finite)
"$A" heat --mesh "$D" --iso --exact plane --contour-out "$T.seg" --contour-step 0.1 > "$T.out" 2>"$T.err" || bad "heat with contours: $(cat "$T.err")"
[ "$(grep -c . "$T.seg")" -gt 10 ] || bad "contour file has no segments"
"$A" heat --mesh "$D" --iso --exact plane --source 3 --nsrc 3 > "$T.out" 2>"$T.err" || bad "heat --source 3 --nsrc 3: $(cat "$T.err")"
"$A" bracket --mesh "$T.torus.off" > "$T.out" 2>"$T.err" || bad "bracket on the torus: $(cat "$T.err")"
grep -qi nan "$T.out" && bad "bracket row has NaN"
[ $fail -eq 0 ] && echo "hostile_apps: ok"
exit $fail
