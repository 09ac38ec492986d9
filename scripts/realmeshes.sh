#!/bin/sh
# realmeshes.sh: extract OFF meshes of Debian's libcgal-demo data (data/meshes/NAME.off in its
# data.tar.gz) into DIR at run time; they are never committed (meshes/ is gitignored).
#
#   scripts/realmeshes.sh DIR NAME [NAME ...]      e.g. scripts/realmeshes.sh meshes/real bunny00 knot1
#
# A mesh already in DIR is kept.  Exit 1 with one line if the archive or a member is missing.
set -u
[ $# -ge 2 ] || { sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
DIR=$1; shift
TAR=""
for t in /usr/share/doc/libcgal-demo/data.tar.gz /usr/share/doc/libcgal-dev/data.tar.gz; do
    [ -f "$t" ] && { TAR=$t; break; }
done
mkdir -p "$DIR" || exit 1
want=""
for n in "$@"; do
    case $n in *[!A-Za-z0-9_.-]*|'') echo "realmeshes.sh: bad mesh name '$n'" >&2; exit 2 ;; esac
    [ -s "$DIR/$n.off" ] || want="$want data/meshes/$n.off"
done
[ -z "$want" ] && exit 0
[ -n "$TAR" ] || { echo "realmeshes.sh: libcgal-demo's data.tar.gz not found (apt-get install libcgal-demo; scripts/deps.sh)" >&2; exit 1; }
T=$(mktemp -d) || exit 1
trap 'rm -rf "$T"' EXIT
# shellcheck disable=SC2086
tar -xzf "$TAR" -C "$T" $want 2> "$T/err" || { echo "realmeshes.sh: $TAR: $(head -1 "$T/err")" >&2; exit 1; }
for n in "$@"; do
    [ -s "$DIR/$n.off" ] && continue
    mv "$T/data/meshes/$n.off" "$DIR/$n.off.tmp" && mv "$DIR/$n.off.tmp" "$DIR/$n.off" || exit 1
done
