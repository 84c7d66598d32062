"""Huge inputs, run by hand (minutes, gigabytes): railtools must process
them in constant memory and count every sample.

    RAIL_BUILD=build /usr/bin/python3 bench/huge/huge.py [rf64|csv|records|all]
        [--dir DIR] [--keep] [--reference]

rf64     a > 4 GiB RF64 recording (PCM16 mono, 2.4e9 frames > 2^31, made
         sparse: a header, 1 MiB of tone at each end, zeros between) through
         railwelch: n_samples and end_s exact, a gate near the end (--start)
         exact, peak RSS against the same file format at 60 s.
csv      a 10-million-line CSV (time column at 10 kHz) through railwelch:
         n_samples exact; with --reference also numpy.loadtxt +
         scipy.signal.welch on the same file, side by side.
records  a stream of 100,000 psd records through railpeaks: one peaks block
         per record, each with the planted peak; RSS against 1,000 records.

Prints wall time and peak RSS (GNU time) of each run and the ratios; exits
1 when a check fails.  Files go to --dir (default: a fresh folder in
$TMPDIR) and are deleted afterwards unless --keep.
"""

import argparse
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile

BUILD = os.environ.get("RAIL_BUILD", "build")
failures = []


def tool(name):
    return os.path.join(BUILD, "tools", name)


def timed(argv, stdin=None, stdout=subprocess.PIPE):
    """Run argv under GNU time: (CompletedProcess, seconds, peak RSS MiB)."""
    fd, tf = tempfile.mkstemp()
    os.close(fd)
    try:
        p = subprocess.run(["/usr/bin/time", "-f", "%e %M", "-o", tf] + argv,
                           stdin=stdin, stdout=stdout, stderr=subprocess.PIPE)
        with open(tf) as f:
            last = f.read().strip().split("\n")[-1].split()
        return p, float(last[0]), int(last[1]) / 1024.0
    finally:
        os.unlink(tf)


def check(cond, what):
    print("  %s: %s" % ("ok" if cond else "FAILED", what))
    if not cond:
        failures.append(what)


def meta(text, key):
    for line in text.split("\n"):
        if line.startswith("# %s: " % key):
            return line.split(": ", 1)[1]
    return None


def free_bytes(d):
    st = os.statvfs(d)
    return st.f_bavail * st.f_frsize


# ----------------------------------------------------------------- RF64

def write_rf64(path, frames, rate, sparse=True):
    """PCM16 mono RF64: ds64 carries the 64-bit sizes; a tone in the first
    and last MiB, zeros (a hole) between."""
    data = 2 * frames
    fmt = struct.pack("<HHIIHH", 1, 1, rate, 2 * rate, 2, 16)
    header = (b"RF64" + struct.pack("<I", 0xFFFFFFFF) + b"WAVE" +
              b"ds64" + struct.pack("<IQQQI", 28, 0, data, frames, 0) +
              b"fmt " + struct.pack("<I", len(fmt)) + fmt +
              b"data" + struct.pack("<I", 0xFFFFFFFF))
    riff = len(header) + data - 8
    header = header[:20] + struct.pack("<Q", riff) + header[28:]
    n = min(frames, 1 << 19)
    tone = b"".join(struct.pack("<h", int(8000 * math.sin(
        2 * math.pi * 500 * i / rate))) for i in range(n))
    with open(path, "wb") as f:
        f.write(header)
        f.write(tone)
        f.truncate(len(header) + data)
        f.seek(len(header) + data - len(tone))
        f.write(tone)
    return len(header) + data


def bench_rf64(d):
    rate, frames = 10000, 2400000000
    size = 2 * frames + 80
    print("rf64: %d frames (%.2f GiB, > 2^31 frames), %d Hz" % (
        frames, size / 2 ** 30, rate))
    if free_bytes(d) < 64 << 20:
        check(False, "free space in %s" % d)
        return
    big, small = os.path.join(d, "huge.rf64"), os.path.join(d, "small.rf64")
    write_rf64(big, frames, rate)
    write_rf64(small, 60 * rate, rate)
    used = os.stat(big).st_blocks * 512
    print("  file %.2f GiB apparent, %.1f MiB on disk" % (
        os.path.getsize(big) / 2 ** 30, used / 2 ** 20))
    p, t, rss = timed([tool("railwelch"), "-q", big])
    out = p.stdout.decode(errors="replace")
    print("  railwelch huge: %.1f s, %.1f MiB peak RSS, %.0f Msamples/s" % (
        t, rss, frames / t / 1e6))
    check(p.returncode == 0, "railwelch exit 0 (%s)" % p.stderr.decode(
        errors="replace").strip()[:200])
    check(meta(out, "n_samples") == str(frames), "n_samples %s == %d" % (
        meta(out, "n_samples"), frames))
    end = meta(out, "end_s")
    check(end is not None and float(end) == frames / rate,
          "end_s %s == %g" % (end, frames / rate))
    p2, t2, rss2 = timed([tool("railwelch"), "-q", small])
    print("  railwelch 60 s: %.2f s, %.1f MiB peak RSS" % (t2, rss2))
    print("  RSS ratio huge/60 s: %.2f" % (rss / rss2))
    check(rss <= 1.5 * rss2 + 8, "constant memory (%.1f vs %.1f MiB)" % (
        rss, rss2))
    # A gate near the end: frame indices beyond 2^31 must be exact.
    start = 239000
    p3, t3, _ = timed([tool("railwelch"), "-q", "--start", str(start), big])
    out3 = p3.stdout.decode(errors="replace")
    check(meta(out3, "n_samples") == str(frames - start * rate),
          "--start %d s: n_samples %s == %d (%.1f s)" % (
              start, meta(out3, "n_samples"), frames - start * rate, t3))


# ------------------------------------------------------------------ CSV

def bench_csv(d, reference):
    n, rate = 10000000, 10000
    path = os.path.join(d, "huge.csv")
    print("csv: %d lines at %d Hz" % (n, rate))
    if free_bytes(d) < 1 << 30:
        check(False, "free space in %s" % d)
        return
    subprocess.run(["awk", "BEGIN { print \"t,a\"; for (i = 0; i < %d; i++)"
                    " printf \"%%.4f,%%.6f\\n\", i / %d, sin(i * 0.3141) }"
                    % (n, rate)], stdout=open(path, "w"), check=True)
    print("  file %.0f MiB" % (os.path.getsize(path) / 2 ** 20))
    p, t, rss = timed([tool("railwelch"), "-q", path])
    out = p.stdout.decode(errors="replace")
    print("  railwelch: %.1f s, %.1f MiB peak RSS" % (t, rss))
    check(p.returncode == 0, "railwelch exit 0 (%s)" % p.stderr.decode(
        errors="replace").strip()[:200])
    check(meta(out, "n_samples") == str(n), "n_samples %s == %d" % (
        meta(out, "n_samples"), n))
    check(meta(out, "fs_hz") is not None and
          abs(float(meta(out, "fs_hz")) - rate) < 1e-6 * rate,
          "fs_hz %s from the time column" % meta(out, "fs_hz"))
    if reference:
        script = ("import numpy as np, scipy.signal as s\n"
                  "x = np.loadtxt(%r, delimiter=',', skiprows=1)\n"
                  "s.welch(x[:, 1], fs=%d, nperseg=2048)\n" % (path, rate))
        _, tr, rssr = timed(["/usr/bin/python3", "-c", script])
        print("  numpy.loadtxt + scipy welch: %.1f s, %.1f MiB" % (tr, rssr))
        print("  ratios (reference/railwelch): time %.1f, memory %.1f" % (
            tr / t, rssr / rss))


# -------------------------------------------------------------- records

def psd_stream(path, nrec):
    """nrec psd blocks of 65 bins (0-1250 Hz), each with one peak at a
    record-dependent bin in 400-1000 Hz."""
    df = 1250.0 / 64
    with open(path, "w") as f:
        for r in range(nrec):
            peak = 21 + r % 30
            rows = []
            for k in range(65):
                v = 1e-6 * (1 + 99 * (k == peak) + 20 * (abs(k - peak) == 1))
                rows.append("%.17g\t%.17g\n" % (k * df, v))
            f.write("# rail-stream 1\n# table: psd\n# record: r%06d/ch1\n"
                    "# fs_hz: 2500\n# nfft: 128\n# columns: freq_hz\tpsd\n"
                    "# units: Hz\tm2 s-4 Hz-1\n" % r)
            f.write("".join(rows))


def bench_records(d):
    n = 100000
    print("records: %d psd blocks through railpeaks" % n)
    big, small = os.path.join(d, "many.stream"), os.path.join(d, "few.stream")
    psd_stream(big, n)
    psd_stream(small, 1000)
    print("  stream %.0f MiB" % (os.path.getsize(big) / 2 ** 20))
    with open(big) as f:
        p, t, rss = timed([tool("railpeaks")], stdin=f)
    out = p.stdout.decode(errors="replace")
    print("  railpeaks: %.1f s (%.0f records/s), %.1f MiB peak RSS" % (
        t, n / t, rss))
    check(p.returncode == 0, "railpeaks exit 0 (%s)" % p.stderr.decode(
        errors="replace").strip()[:200])
    blocks = out.count("# table: peaks\n")
    check(blocks == n, "%d peaks blocks for %d records" % (blocks, n))
    zero = out.count("# n_peaks: 0\n")
    check(zero == 0, "every record has its planted peak (%d without)" % zero)
    with open(small) as f:
        _, t2, rss2 = timed([tool("railpeaks")], stdin=f,
                            stdout=subprocess.DEVNULL)
    print("  railpeaks 1000 records: %.2f s, %.1f MiB; RSS ratio %.2f" % (
        t2, rss2, rss / rss2))
    check(rss <= 1.5 * rss2 + 8, "constant memory (%.1f vs %.1f MiB)" % (
        rss, rss2))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("what", nargs="?", default="all",
                    choices=["rf64", "csv", "records", "all"])
    ap.add_argument("--dir")
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--reference", action="store_true")
    a = ap.parse_args()
    d = a.dir or tempfile.mkdtemp(prefix="rail-huge-")
    os.makedirs(d, exist_ok=True)
    try:
        if a.what in ("rf64", "all"):
            bench_rf64(d)
        if a.what in ("csv", "all"):
            bench_csv(d, a.reference)
        if a.what in ("records", "all"):
            bench_records(d)
    finally:
        if not a.keep:
            shutil.rmtree(d, ignore_errors=True)
    print("%d check(s) failed" % len(failures) if failures else "all ok")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
