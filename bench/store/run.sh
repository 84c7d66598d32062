#!/bin/sh
# Store cost, 10 vs 2000 records: sh bench/store/run.sh [BUILD] [N]
# (BUILD: a configured meson build folder, default build).
set -e
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-build}
n=${2:-2000}
ninja -C "$build" lib/librail.a >/dev/null
work=$(mktemp -d /tmp/bench_store.XXXXXX)
cc -O2 -o "$work/bench_store" "$src/bench/store/bench_store.c" \
    $(for d in "$src"/lib/*/; do printf -- "-I%s " "$d"; done) -I"$build" $(pkg-config --cflags hdf5) \
    "$build/lib/librail.a" \
    $(pkg-config --libs hdf5) -lhdf5_hl -lm
"$work/bench_store" "$work" "$n"
du -sh "$work/big.h5" "$work/big.h5.d" | sed 's/^/size: /'
rm -rf "$work"
