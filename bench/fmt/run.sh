#!/bin/sh
# rail_fmt17 against snprintf("%.17g"), same run: sh bench/fmt/run.sh [BUILD] [N]
# (BUILD: a configured meson build folder, default build; N numbers, 1e6).
set -e
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-build}
ninja -C "$build" lib/librail_core.a >/dev/null
work=$(mktemp -d /tmp/bench_fmt.XXXXXX)
trap 'rm -rf "$work"' EXIT
cc -O2 -o "$work/bench_fmt" "$src/bench/fmt/bench_fmt.c" -I"$src/lib" \
    -I"$build" "$build/lib/librail_core.a" -lm
"$work/bench_fmt" "${2:-1000000}"
