#!/bin/sh
# rail_dtoa against glibc's snprintf("%.17g") and glibc's shortest, same run:
# sh bench/fmt/run.sh [BUILD] [N]
# (BUILD: a configured meson build folder, default build; N numbers, 1e6).
set -e
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-build}
work=$(mktemp -d /tmp/bench_fmt.XXXXXX)
trap 'rm -rf "$work"' EXIT
cc -O2 -D_DEFAULT_SOURCE -o "$work/bench_fmt" "$src/bench/fmt/bench_fmt.c" \
    "$src/lib/core/dtoa.c" "$src/lib/core/stream.c" "$src/lib/core/error.c" -I"$src/lib/core" \
    -I"$build" -lm
"$work/bench_fmt" "${2:-1000000}"
