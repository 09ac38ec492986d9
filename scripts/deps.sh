#!/bin/sh
# deps.sh: install the Debian packages the project needs, skipping apt when all are present.
set -eu
PKGS="gcc g++ make pkg-config libsuitesparse-dev liblapacke-dev libopenblas-dev \
libcgal-dev libgmp-dev libmpfr-dev libboost-dev gnuplot-nox libcmocka-dev \
libinih-dev libmatheval-dev valgrind python3 libeigen3-dev"
missing=""
for p in $PKGS; do
    dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "deps.sh: installing:$missing" >&2
if [ "$(id -u)" != 0 ]; then
    echo "deps.sh: missing packages:$missing (run as root or install them)" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >&2
# shellcheck disable=SC2086
apt-get install -y -qq --no-install-recommends $missing >&2
