#!/bin/sh
# run.sh - builds the libFuzzer harnesses with clang and runs each one.
#
#   run.sh SRCDIR BUILDDIR "SOURCES" "LIBS" [HARNESS...]
#
# SOURCES are the library sources (headers are skipped), LIBS what the
# program links.  FUZZ_TIME (seconds, default 60) is the run time of each
# harness; FUZZ_JOBS (default 1) how many run at once.  New corpus
# entries go to BUILDDIR/build-fuzz/corpus/HARNESS, crashes to
# BUILDDIR/build-fuzz/crashes/; copy a crash into
# tests/fuzz/HARNESS/regressions/ once it is fixed.
set -eu
src=$1 build=$2 sources=$3 libs=$4
shift 4
harnesses=${*:-table params modelfile selector cmdline}
time=${FUZZ_TIME:-60}
jobs=${FUZZ_JOBS:-1}
CLANG=${CLANG:-clang}
CLANGXX=${CLANGXX:-clang++}
out=$build/build-fuzz
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined"
cflags="-g -O1 -fno-omit-frame-pointer $san -fsanitize=fuzzer-no-link \
-std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wno-unknown-pragmas \
-I$src/src -I$build -DFUZZ_SRCDIR=\"$src\" -DBIODYN_DATADIR=\"$src/share\""
# glibc's complex.h gives clang no CMPLX; clang has the builtin.
cflags="$cflags -DCMPLX(x,y)=__builtin_complex((double)(x),(double)(y))"
cxxflags="-g -O1 -fno-omit-frame-pointer $san -fsanitize=fuzzer-no-link \
-std=c++17 -Wno-unknown-pragmas -I$src/src -I$build \
$(pkg-config --cflags eigen3)"

mkdir -p "$out/obj" "$out/crashes"
objs=""
for f in $sources; do
	case $f in
	*.c)	o=$out/obj/$(basename "$f" .c).o
		[ "$o" -nt "$src/$f" ] || $CLANG $cflags -c "$src/$f" -o "$o" ;;
	*.cc)	o=$out/obj/$(basename "$f" .cc).o
		[ "$o" -nt "$src/$f" ] || $CLANGXX $cxxflags -c "$src/$f" -o "$o" ;;
	*)	continue ;;
	esac
	objs="$objs $o"
done
$CLANG $cflags -c "$src/tests/fuzz/fuzz_util.c" -o "$out/obj/fuzz_util.o"

for h in $harnesses; do
	$CLANG $cflags -c "$src/tests/fuzz/fuzz_$h.c" -o "$out/obj/fuzz_$h.o"
	$CLANGXX -fsanitize=fuzzer $san -o "$out/fuzz_$h" "$out/obj/fuzz_$h.o" \
	    "$out/obj/fuzz_util.o" $objs $libs
done
[ "$time" -gt 0 ] || exit 0

status=0
run_one() {
	h=$1
	mkdir -p "$out/corpus/$h"
	seeds=$src/tests/fuzz/$h
	regs=""
	[ -d "$seeds/regressions" ] && regs=$seeds/regressions
	echo "fuzz: $h for $time s"
	rc=0
	BIODYN_SHARE=$src/share "$out/fuzz_$h" -max_total_time="$time" \
	    -timeout=20 -close_fd_mask=3 -print_final_stats=1 \
	    -artifact_prefix="$out/crashes/$h-" \
	    "$out/corpus/$h" "$seeds" $regs > "$out/$h.log" 2>&1 || rc=$?
	tail -n 12 "$out/$h.log" | grep -E 'stat::|Done|ERROR|SUMMARY' || :
	[ $rc -eq 0 ] && echo "fuzz: $h clean" || echo "fuzz: $h FAILED ($out/$h.log)"
	return $rc
}
n=0
pids=""
for h in $harnesses; do
	run_one "$h" &
	pids="$pids $!"
	n=$((n + 1))
	if [ $n -ge "$jobs" ]; then
		for p in $pids; do wait "$p" || status=1; done
		pids="" n=0
	fi
done
for p in $pids; do wait "$p" || status=1; done
exit $status
