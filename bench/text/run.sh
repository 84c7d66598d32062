#!/bin/sh
# The text reader against pandas.read_csv on 10-million-line exports (a
# plain CSV, and an HBM catman one: preamble, ';', decimal commas, CRLF),
# side by side in one run; CPU time (user + system), best of three.
# pandas is told the layout (sep, decimal, skiprows), railtools detects it.
# Also railwelch whole (read + Welch PSD) against read_csv + scipy welch.
#     sh bench/text/run.sh [BUILD_DIR] [ROWS]
# Needs /usr/bin/python3 with numpy, scipy and pandas, and cc.
set -eu
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
rows=${2:-10000000}
py=/usr/bin/python3
work=${TMPDIR:-/tmp}/railtext-bench
mkdir -p "$work"
ninja -C "$build" lib/signal/librail_signal.a lib/core/librail_core.a tools/railwelch >/dev/null
cc -O2 -o "$work/bench_text" "$src/bench/text/bench_text.c" -I"$src/lib/signal" \
    -I"$src/lib/core" -I"$build" "$build/lib/signal/librail_signal.a" "$build/lib/core/librail_core.a" \
    $(pkg-config --libs sndfile fftw3) -lm
cat > "$work/pandas_read.py" <<'PY'
import sys
import time
import pandas as pd
from scipy import signal
path, kind, what = sys.argv[1:4]
t0 = time.process_time()
if kind == "catman":
    d = pd.read_csv(path, sep=";", decimal=",", skiprows=2, encoding="latin-1")
else:
    d = pd.read_csv(path)
x = d.iloc[:, 1:].to_numpy(dtype=float)
if what == "welch":
    fs = 1 / (d.iloc[1, 0] - d.iloc[0, 0])
    for j in range(x.shape[1]):
        signal.welch(x[:, j], fs=round(fs), nperseg=2048)
print("%.3f %d %d %s" % (time.process_time() - t0, x.shape[0], x.shape[1],
      " ".join("%.10g" % s for s in x.sum(axis=0))))
PY
best() { for i in 1 2 3; do "$@"; done | sort -n | head -1; }
cpu() { $py "$src/bench/welch/measure.py" "$@" | awk '{ print $4 }'; }
for kind in plain catman; do
	f=$work/$kind-$rows.csv
	[ -f "$f" ] || "$work/bench_text" gen "$f" "$rows" $kind
	cat "$f" > /dev/null
	set -- $(best "$work/bench_text" read "$f"); c=$1; cs="$4 $5"
	set -- $(best $py "$work/pandas_read.py" "$f" $kind read); p=$1; ps="$4 $5"
	set -- $(best cpu "$build/tools/railwelch" -q "$f"); w=$1
	set -- $(best $py "$work/pandas_read.py" "$f" $kind welch); pw=$1
	# Peak memory (MiB), one run each.
	wm=$($py "$src/bench/welch/measure.py" "$build/tools/railwelch" -q "$f" | awk '{ print $2 }')
	pm=$($py "$src/bench/welch/measure.py" $py "$work/pandas_read.py" "$f" $kind welch | awk '{ print $2 }')
	echo "$kind: $rows rows, $(du -m "$f" | cut -f1) MB"
	echo "  read:  railtools $c s   pandas.read_csv $p s   ratio pandas/railtools $(echo "$p $c" | awk '{ printf "%.2f", $1 / $2 }')"
	echo "  sums:  railtools $cs   pandas $ps"
	echo "  PSD:   railwelch $w s   read_csv + scipy welch $pw s   ratio $(echo "$pw $w" | awk '{ printf "%.2f", $1 / $2 }')"
	echo "  peak memory: railwelch $wm MiB   read_csv + scipy welch $pm MiB"
done
