#!/bin/sh
# setup.sh - install what biodyn needs (Debian), build it, run the main job.
#
#   ./setup.sh          install missing packages, build, run the main job
#   ./setup.sh build    install missing packages and build only
set -eu
cd "$(dirname "$0")"

PKGS="gcc g++ make autoconf automake libtool pkg-config libreadline-dev \
libncurses-dev libceres-dev liblapack-dev gnuplot-nox tmux parallel python3 \
python3-pandas r-base-core"

missing=""
for p in $PKGS; do
	dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null |
	    grep -q '^install ok installed$' || missing="$missing $p"
done
if [ -n "$missing" ]; then
	echo "setup: installing Debian packages:$missing"
	if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
	$sudo apt-get update -qq
	DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq \
	    --no-install-recommends $missing
fi

[ -x configure ] && [ configure -nt configure.ac ] || autoreconf -fi
[ -f Makefile ] && [ Makefile -nt Makefile.am ] && [ config.status -nt configure ] ||
	./configure -q
make -j"$(nproc)"

case "${1:-run}" in
build)	;;
run)	echo "setup: running share/examples/quickstart.bd"
	./biodyn share/examples/quickstart.bd ;;
*)	echo "usage: ./setup.sh [build]" >&2; exit 2 ;;
esac
