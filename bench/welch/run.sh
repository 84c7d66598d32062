#!/bin/sh
# railwelch against scipy (scipy.io.wavfile.read + scipy.signal.welch) on a
# 1-hour 10 kHz float WAV, side by side in one run, with the floors (reading
# the file alone with libsndfile; the FFTs alone) and the peak memory of a
# 6-minute file for comparison.  Run by hand:
#     bench/welch/run.sh [BUILD_DIR]        (default: build)
# Needs /usr/bin/python3 with numpy and scipy, cc, libsndfile and fftw3.
set -eu
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
welch=$build/tools/railwelch
py=/usr/bin/python3
work=${TMPDIR:-/tmp}/railwelch-bench
mkdir -p "$work"
cc -O2 -o "$work/floor" "$src/bench/welch/floor.c" \
    $(pkg-config --cflags --libs sndfile fftw3)

for mins in 60 6; do
	f=$work/noise$mins.wav
	[ -f "$f" ] || $py - "$f" "$mins" <<'PY'
import sys
import numpy as np
import scipy.io.wavfile
fs = 10000
n = int(sys.argv[2]) * 60 * fs
rng = np.random.default_rng(1)
t = np.arange(n, dtype=np.float32) / fs
x = (0.1 * rng.standard_normal(n, dtype=np.float32)
     + 0.3 * np.sin(2 * np.pi * 655.0 * t, dtype=np.float32))
scipy.io.wavfile.write(sys.argv[1], fs, x.astype(np.float32))
PY
done
cat > "$work/scipy_welch.py" <<'PY'
import sys
import scipy.io.wavfile
from scipy import signal
fs, x = scipy.io.wavfile.read(sys.argv[1])
f, p = signal.welch(x.astype(float), fs, nperseg=2048)
print(len(p), p.sum())
PY

big=$work/noise60.wav
small=$work/noise6.wav
# Warm the page cache so that every contender reads from memory.
cat "$big" "$small" > /dev/null
# Best of three runs by CPU time (user + system: on a busy machine wall
# time measures the neighbours); wall time is shown too.
m() { for i in 1 2 3; do $py "$src/bench/welch/measure.py" "$@"; done |
	sort -k4 -n | head -1; }
set -- $(m "$welch" -q "$big"); rw_w=$1; rw_rss=$2; rw_t=$4
# Process start-up alone (the dynamic loader maps libsndfile, FFTW, HDF5
# and what HDF5 pulls in); the floors below are timed inside main.
set -- $(m "$welch" --help); su_t=$4
set -- $(m "$welch" -q "$small"); rws_w=$1; rws_rss=$2; rws_t=$4
set -- $(m $py "$work/scipy_welch.py" "$big"); sp_w=$1; sp_rss=$2; sp_t=$4
frames=$((60 * 60 * 10000))
nseg=$(( (frames - 1024) / 1024 ))
# The floors, best of three like the contenders.
read_out=$(for i in 1 2 3; do "$work/floor" read "$big"; done | sort -k5 -n | head -1)
readf_out=$(for i in 1 2 3; do "$work/floor" readf "$big"; done | sort -k5 -n | head -1)
fft_out=$(for i in 1 2 3; do "$work/floor" fft 2048 $nseg; done)
fft_out=$(echo "$fft_out" | grep ESTIMATE | sort -k8 -n | head -1
	echo "$fft_out" | grep MEASURE | sort -k8 -n | head -1)
rd_t=$(echo "$read_out" | awk '{ print $5 }')
rdf_t=$(echo "$readf_out" | awk '{ print $5 }')
ffte_t=$(echo "$fft_out" | awk '/ESTIMATE/ { print $8 }')
fftm_t=$(echo "$fft_out" | awk '/MEASURE/ { print $8 }')

echo "1-hour 10 kHz float WAV ($frames samples), nperseg 2048, hann, 50 %"
printf '%-34s %9s %9s %12s\n' "" "CPU (s)" "wall (s)" "peak RSS (MiB)"
printf '%-34s %9s %9s %12s\n' "railwelch, 1 hour" "$rw_t" "$rw_w" "$rw_rss"
printf '%-34s %9s %9s %12s\n' "railwelch, 6 minutes" "$rws_t" "$rws_w" "$rws_rss"
printf '%-34s %9s %9s %12s\n' "scipy wavfile.read + welch, 1 h" "$sp_t" "$sp_w" "$sp_rss"
printf '%-34s %9s\n' "railwelch --help (start-up alone)" "$su_t"
printf '%-34s %9s\n' "floor: sf_readf_double alone" "$rd_t"
printf '%-34s %9s\n' "floor: sf_readf_float alone" "$rdf_t"
printf '%-34s %9s\n' "floor: $nseg FFTs, ESTIMATE plan" "$ffte_t"
printf '%-34s %9s\n' "floor: $nseg FFTs, MEASURE plan" "$fftm_t"
awk -v a="$sp_t" -v b="$rw_t" -v r="$rd_t" -v q="$rdf_t" -v f="$ffte_t" \
    -v n="$nseg" 'BEGIN {
	printf "floor = sf_readf_double of the same file alone + the same %d\n", n
	printf "        r2c FFTs of 2048 points alone (ESTIMATE plan, as railwelch)\n"
	printf "        = %.3f s CPU\n", r + f
	printf "scipy / railwelch CPU time:          %.1fx  (goal >= 10x)\n", a / b
	printf "railwelch / floor CPU:               %.2fx (goal <= 1.5x)\n", b / (r + f)
	printf "railwelch / (float read + FFT) CPU:  %.2fx (stricter floor)\n", b / (q + f)
}'
