#!/bin/sh
# hostile_inputs.test.sh: issue 10 items 9 and 10 on the C side: FIFOs, devices and directories
# given as a case, mesh or peer file are refused at once with ONE line (they used to block
# forever); messages that used to mislead (isolated vertex, three faces on one edge).
BUILD=${BUILD:-build}
B=$BUILD/bin
T=${TMPDIR:-/tmp}/dt2_hostile_inputs.$$
D=harness/tests/data/disk_h0.3.off
C=cases/disk-pink.ini
fail=0
trap 'rm -rf "$T".*' EXIT
bad() { echo "FAIL: $*"; fail=1; }
# refuse WHAT PATTERN CMD...: exit 1, exactly one line on stderr matching PATTERN, within 10 s
refuse() {
    what=$1; pat=$2; shift 2
    timeout 10 "$@" >/dev/null 2>"$T.err"; rc=$?
    if [ "$rc" -ne 1 ] || [ "$(wc -l < "$T.err")" -ne 1 ] || ! grep -q -- "$pat" "$T.err"; then
        bad "$what: want exit 1 and one line matching '$pat', got exit $rc: $(head -c 300 "$T.err")"
    fi
}
mkfifo "$T.fifo.off" "$T.fifo.ini" || { echo "mkfifo failed"; exit 1; }
mkdir "$T.dir.off"
for p in "$T.fifo.off:FIFO" "/dev/zero:character device" "$T.dir.off:directory"; do
    f=${p%%:*} k=${p#*:}
    refuse "mesh-info on a $k" "$k" "$B/mesh-info" "$f"
    refuse "harness run --mesh $k" "$k" "$B/harness" run --case "$C" --mesh "$f" --variant full
    refuse "dt2-apps --mesh $k" "$k" "$B/dt2-apps" heat --mesh "$f" --iso
    refuse "dt2-apps --peer $k" "$k" "$B/dt2-apps" heat --mesh "$D" --iso --peer "$f"
done
for p in "$T.fifo.ini:FIFO" "/dev/zero:character device"; do
    f=${p%%:*} k=${p#*:}
    refuse "harness check --case $k" "$k" "$B/harness" check --case "$f"
    refuse "harness run --case $k" "$k" "$B/harness" run --case "$f" --mesh "$D" --variant full
done

# item 10: an isolated vertex is named, not "is H^sigma elliptic?"
printf 'OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n7 7 0\n3 0 1 2\n3 0 2 3\n' > "$T.iso.off"
refuse "heat on a mesh with an isolated vertex" "vertex 4 is used by no face" "$B/dt2-apps" heat --mesh "$T.iso.off" --iso
grep -q "elliptic" "$T.err" && bad "isolated vertex still blamed on ellipticity"
# item 10: three faces on one edge are a non-manifold edge, in every face order
for order in "0 1 2/1 0 3/0 1 4" "0 1 2/0 1 4/1 0 3" "1 0 3/0 1 2/1 0 4"; do
    { printf 'OFF\n5 3 0\n0 0 0\n1 0 0\n0.5 1 0\n0.5 -1 0\n0.5 0.5 1\n'
      echo "$order" | tr '/' '\n' | sed 's/^/3 /'; } > "$T.nm.off"
    refuse "three faces on one edge ($order)" "non-manifold edge" "$B/mesh-info" "$T.nm.off"
done
# item 10: a Latin-1 byte in a case comment is fine for the C reader
cp "$C" "$T.lat.ini" && printf '# caf\351 au lait\n' >> "$T.lat.ini"
"$B/harness" check --case "$T.lat.ini" >/dev/null 2>"$T.err" || bad "Latin-1 comment refused: $(cat "$T.err")"
# ... and sweep.py's case table takes it without a traceback (it crashed with a UnicodeDecodeError)
mkdir "$T.lat" && cp "$T.lat.ini" "$T.lat/disk-pink.ini"
python3 -c "import sys; sys.path.insert(0, 'scripts'); import sweep; c = sweep.read_cases(sys.argv[1]); \
assert len(c) == 1 and c[0]['name'] == 'disk-pink', c" "$T.lat" 2>"$T.err" \
    || bad "sweep.read_cases on a Latin-1 comment: $(tail -1 "$T.err")"

# item 6: on one triangle the exact edge integrals of disk-pink are round-off noise (its
# potential -2xy vanishes at every vertex): refused by the stated rule, not err_mass 2.9e16
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > "$T.tri.off"
refuse "harness run on one triangle (exact omega = noise)" "round-off noise" "$B/harness" run --case "$C" --mesh "$T.tri.off" --variant all
[ $fail -eq 0 ] && echo "hostile_inputs: ok"
exit $fail
