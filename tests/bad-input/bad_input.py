"""Hostile and broken inputs for every tool (SPEC section 7 and the bad-input
lists of the issues), from one data-driven table.

Every case runs a tool in a scratch folder and checks: the exit status
(1 data error, 2 usage error, or the listed set), the first stderr line
against a pattern (`tool: file: message` for data errors, `tool: message`
for usage errors), no crash (signal, sanitizer report), no hang (timeout),
and where the case says so: finite numbers in the output, files left
byte-identical.  Cases whose tool is not built yet are TAP SKIPs.

Interrupted pipes: the tools keep the default SIGPIPE disposition, so
`railwelch big.wav | head -1` ends quietly, killed by SIGPIPE (status 141
in a shell) or with 0, with nothing on stderr.  When the parent ignores
SIGPIPE, a tool sees EPIPE instead: then it must stop promptly with status
0 or 1 and at most a one-line message, never loop or crash.
"""

import hashlib
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

import railtest

TOOLS = ["railwelch", "railpeaks", "railmatch", "railmodel", "railsynth",
         "railstore", "railplot", "railreport"]
WRAPPED = bool(os.environ.get("RAIL_TOOL_WRAPPER"))
TIMEOUT = 60 * (20 if WRAPPED else 1)
CRASH = re.compile(r"Sanitizer|runtime error|Segmentation|core dumped|"
                   r"Assertion|Traceback|==\d+==")

tap = railtest.Tap()
_available = {}
# The table's cases are independent: they are queued and run concurrently
# (valgrind makes each run cost about a second), then reported in order.
PENDING = []


def available(name):
    """A tool is there when it is built and is not a placeholder (a tool
    whose --help fails otherwise is tested, and fails its cases)."""
    if name not in _available:
        path = railtest.tool(name)
        ok = os.path.exists(path)
        if ok:
            p = subprocess.run([path, "--help"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE)
            ok = b"not implemented" not in p.stdout + p.stderr
        _available[name] = ok
    return _available[name]


def skip(desc, reason):
    tap.n += 1
    print("ok %d - %s # SKIP %s" % (tap.n, desc, reason))
    sys.stdout.flush()


def todo(ok, desc, reason, detail):
    """A known bug, reported and not fixed yet: TAP TODO (meson counts a
    failing TODO as an expected failure, a passing one as unexpected)."""
    tap.n += 1
    print("%s %d - %s # TODO %s" % ("ok" if ok else "not ok", tap.n, desc,
                                    reason))
    if not ok and detail:
        for line in str(detail).splitlines():
            print("#   " + line)
    sys.stdout.flush()


def flush():
    """Run the queued cases, JOBS at a time, and report them in order."""
    from concurrent.futures import ThreadPoolExecutor
    jobs = int(os.environ.get("RAIL_TEST_JOBS", os.cpu_count() or 1))
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        results = list(pool.map(lambda job: job(), PENDING))
    del PENDING[:]
    for r in results:
        if r[0] == "skip":
            skip(r[1], r[2])
            continue
        ok, desc, detail, secs, known = r
        if known:
            todo(ok, desc, known, detail)
        else:
            tap.ok(ok, desc, detail)
        if secs > 5:
            print("# %.1f s" % secs)


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def execute(argv, stdin=None, timeout=None):
    """Run argv (tool names resolved, wrapper applied) in the scratch
    folder; returns (status, stdout, stderr, seconds) with status None on a
    timeout and -N for a signal."""
    cmd = railtest.command(argv)
    t0 = time.time()
    try:
        p = subprocess.run(cmd, input=stdin, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, timeout=timeout or TIMEOUT)
        return p.returncode, p.stdout, p.stderr, time.time() - t0
    except subprocess.TimeoutExpired as e:
        return None, e.stdout or b"", e.stderr or b"", time.time() - t0


def finite_columns(out, columns):
    """'' when every value of the named columns is finite, else why not."""
    try:
        blocks = railtest.parse_stream(out)
    except Exception as e:  # a malformed stream is a failure too
        return "output is not a stream: %s" % e
    if not blocks:
        return "no block in the output"
    for b in blocks:
        for c in columns:
            if c not in b.columns:
                continue
            v = b.col(c)
            if not np.all(np.isfinite(v)):
                return "column %s of %s has %d non-finite values" % (
                    c, b.record, int(np.sum(~np.isfinite(v))))
    return ""


def case(desc, argv, status=1, msg=None, stdin=None, unchanged=(),
         finite=(), stdout_has=None, stderr_has=None, needs=(), known=None,
         timeout=None):
    """One row of the table.  status: int or set; msg: regex for the first
    stderr line (default by status); unchanged: files that must keep their
    bytes; finite: columns that must be finite when the status is 0;
    known: why this case is a known, reported bug (TAP TODO)."""
    tool = argv[0]
    for t in (tool,) + tuple(needs):
        if t in TOOLS and not available(t):
            PENDING.append(lambda: ("skip", desc, "%s is not built yet" % t))
            return
    PENDING.append(lambda: run_case(desc, argv, status, msg, stdin,
                                    unchanged, finite, stdout_has,
                                    stderr_has, known, timeout))


def run_case(desc, argv, status, msg, stdin, unchanged, finite, stdout_has,
             stderr_has, known, timeout):
    tool = argv[0]
    statuses = {status} if isinstance(status, int) else set(status)
    before = {f: sha(f) for f in unchanged if os.path.exists(f)}
    st, out, err, secs = execute(argv, stdin, timeout)
    errtext = err.decode(errors="replace")
    first = errtext.split("\n", 1)[0]
    problems = []
    if st is None:
        problems.append("no answer after %.0f s (hang?)" % secs)
    elif st < 0:
        problems.append("killed by signal %d" % -st)
    elif st not in statuses:
        problems.append("exit status %d, expected %s" % (
            st, "/".join(map(str, sorted(statuses)))))
    if CRASH.search(errtext):
        problems.append("crash report on stderr")
    if st not in (None, 0):
        pattern = msg
        if pattern is None:
            # getopt(3) names the program as invoked (here a path).
            pattern = r"^%s: .+: .+" % tool if st == 1 else \
                r"^(\S*/)?%s: .+" % tool
        if not re.search(pattern, first):
            problems.append("first stderr line %r does not match %r" % (
                first, pattern))
        if re.search(r": *[;:,]|: *$", first):
            problems.append("an empty part in the message %r" % first)
    if st == 0 and finite:
        why = finite_columns(out, finite)
        if why:
            problems.append(why)
    if stdout_has is not None and not re.search(stdout_has, out.decode(
            errors="replace")):
        problems.append("stdout lacks %r" % stdout_has)
    if stderr_has is not None and not re.search(stderr_has, errtext):
        problems.append("stderr lacks %r" % stderr_has)
    for f, h in before.items():
        if not os.path.exists(f) or sha(f) != h:
            problems.append("%s was changed" % f)
    detail = "$ %s\nstatus %s; stderr:\n%s" % (
        " ".join(argv), st, errtext[:2000]) + "\n".join(problems)
    return not problems, desc, detail if problems else None, secs, known


# ---------------------------------------------------------------- fixtures

def write(path, data):
    with open(path, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)


def csv_rows(n, rate=1000.0, header="t,a"):
    t = np.arange(n) / rate
    a = np.sin(2 * np.pi * 50 * t) + 0.01 * np.cos(2 * np.pi * 123 * t)
    lines = [header] if header else []
    lines += ["%.9f,%.9f" % (ti, ai) for ti, ai in zip(t, a)]
    return lines


def fixtures():
    rng = np.random.default_rng(7)
    write("garbage.bin", rng.integers(0, 256, 65536, dtype=np.uint8).tobytes())
    # Junk starting with an MPEG frame sync: libsndfile takes it for MPEG.
    write("mpeg-junk.bin", b"\xff\xfb\x90\x00" + rng.integers(
        0, 256, 4000, dtype=np.uint8).tobytes())
    write("empty.wav", b"")
    write("empty.csv", b"")
    write("notes.txt", "not a store\n")
    write("store.txt", "also not a store; must stay as it is\n")
    if available("railsynth"):
        execute(["railsynth", "-d", "3", "--noise", "0.1", "--tone",
                 "500:0.2", "--full-scale", "2", "ok.wav"])
        execute(["railsynth", "-d", "60", "-c", "4", "--noise", "0.1",
                 "--full-scale", "2", "big.wav"])
    if os.path.exists("ok.wav"):
        data = open("ok.wav", "rb").read()
        write("header-only.wav", data[:44])
        write("truncated.wav", data[:len(data) // 2])
        write("cut-header.wav", data[:30])
        write("junk-after-riff.wav", data[:12] + b"\xff" * 4000)
    write("ok.csv", "\n".join(csv_rows(5000)) + "\n")
    rows = csv_rows(5000)
    rows[100] = rows[100].split(",")[0] + ",abc"
    write("badcell.csv", "\n".join(rows) + "\n")
    rows = csv_rows(5000)
    rows[200] = rows[200].split(",")[0] + ",nan"
    write("nan.csv", "\n".join(rows) + "\n")
    rows = csv_rows(5000)
    rows[300] = "%.9f,0.5" % (float(rows[300].split(",")[0]) + 0.0005)
    write("irregular.csv", "\n".join(rows) + "\n")
    write("norate.csv", "\n".join(r.split(",")[1] for r in
                                  csv_rows(5000, header=None)) + "\n")
    write("short.csv", "\n".join(csv_rows(100)) + "\n")
    write("longline.csv", "t,a\n0," + "1" * (10 << 20) + "\n")
    write("ragged.csv", "\n".join(csv_rows(5000)) + "\n1.0\n")
    if available("railwelch") and os.path.exists("ok.wav"):
        st, out, _, _ = execute(["railwelch", "ok.wav"])
        write("ok.psd", out)
        shutil.copy("ok.wav", "stored.wav")
        execute(["railwelch", "-o", "survey.h5", "stored.wav"])
    if available("railpeaks") and os.path.exists("ok.psd"):
        st, out, _, _ = execute(["railpeaks", "ok.psd"])
        write("ok.peaks", out)
    write("garbage.stream", "freq\tpsd\n1\t2\n")
    write("bad-row.stream", "# rail-stream 1\n# table: psd\n# record: x/ch1\n"
          "# columns: freq_hz\tpsd\n1\t2\n3\n")
    write("no-freq.stream", "# rail-stream 1\n# table: psd\n# record: x/ch1\n"
          "# columns: f\tpsd\n1\t2\n")
    write("nan-psd.stream", "# rail-stream 1\n# table: psd\n# record: x/ch1\n"
          "# fs_hz: 2000\n# columns: freq_hz\tpsd\n" +
          "".join("%d\t%s\n" % (f, "nan" if f == 600 else "1e-3")
                  for f in range(0, 1001, 5)))
    write("neg-psd.stream", "# rail-stream 1\n# table: psd\n# record: x/ch1\n"
          "# fs_hz: 2000\n# columns: freq_hz\tpsd\n" +
          "".join("%d\t%s\n" % (f, "-1" if f == 600 else "1e-3")
                  for f in range(0, 1001, 5)))
    write("v2.stream", "# rail-stream 2\n# table: psd\n")
    write("blank-first.stream", "\n" + open("bad-row.stream").read())
    write("peaks-nospeed.stream", "# rail-stream 1\n# table: peaks\n"
          "# record: x/ch1\n# columns: freq_hz\tprominence_db\n500\t6\n")
    write("bad.params", "s = -40 MN/m2\n")
    write("garbage.params", "this is not a parameter file\n")


# ----------------------------------------------------------------- cases

def welch_cases():
    W = "railwelch"
    case("railwelch: missing file", [W, "missing.wav"],
         msg=r"^railwelch: missing\.wav: .+")
    case("railwelch: empty file", [W, "empty.wav"],
         msg=r"^railwelch: empty\.wav: .+")
    case("railwelch: empty CSV", [W, "--rate", "1kHz", "empty.csv"],
         msg=r"^railwelch: empty\.csv: .+")
    case("railwelch: garbage file", [W, "garbage.bin"],
         msg=r"^railwelch: garbage\.bin: .+")
    case("railwelch: junk with an MPEG frame sync", [W, "mpeg-junk.bin"],
         msg=r"^railwelch: mpeg-junk\.bin: .+",
         stderr_has=r"^railwelch: mpeg-junk\.bin: [^\n]+\n$")
    # A fuzz replay input: an option byte, then the WAV file.
    hang = os.path.join(os.environ.get("RAIL_SRC", "."), "tests", "fuzz",
                        "regress", "sound", "libsndfile-1118-hang")
    if os.path.exists(hang):
        with open(hang, "rb") as f:
            write("hang.wav", f.read()[1:])
        case("railwelch: malformed WAV INFO chunk (libsndfile issue #1118)",
             [W, "hang.wav"], timeout=10,
             msg=r"^railwelch: hang\.wav: not a sound file or a text "
             r"table \(libsndfile: .+\)$")
    case("railwelch: directory", [W, "."], msg=r"^railwelch: \.: .+")
    case("railwelch: WAV header only", [W, "header-only.wav"],
         msg=r"^railwelch: header-only\.wav: .+")
    case("railwelch: WAV cut inside the header", [W, "cut-header.wav"],
         msg=r"^railwelch: cut-header\.wav: .+")
    case("railwelch: RIFF then junk", [W, "junk-after-riff.wav"],
         msg=r"^railwelch: junk-after-riff\.wav: .+")
    # A WAV cut in its data is still readable up to the cut; libsndfile
    # gives the frames present.  Either a clear error or a PSD of what is
    # there (with finite numbers) is acceptable; silence is not required.
    case("railwelch: WAV truncated in the data", [W, "truncated.wav"],
         status={0, 1}, msg=r"^railwelch: truncated\.wav: .+",
         finite=("psd",))
    case("railwelch: binary junk on stdin", [W],
         stdin=open("garbage.bin", "rb").read(),
         msg=r"^railwelch: (-|stdin|<stdin>): .+")
    case("railwelch: empty stdin", [W, "-"], stdin=b"",
         msg=r"^railwelch: (-|stdin|<stdin>): .+")
    case("railwelch: bad CSV cell", [W, "badcell.csv"],
         msg=r"^railwelch: badcell\.csv: .+", stderr_has=r"line 10[12]")
    case("railwelch: NaN sample", [W, "nan.csv"],
         msg=r"^railwelch: nan\.csv: .+", stderr_has=r"(?i)nan")
    case("railwelch: irregular time column", [W, "irregular.csv"],
         msg=r"^railwelch: irregular\.csv: .+", stderr_has=r"line 30[123]")
    case("railwelch: CSV without time column and --rate", [W, "norate.csv"],
         status={1, 2}, msg=r"^railwelch: (norate\.csv: )?.+",
         stderr_has=r"rate")
    case("railwelch: shorter than one segment", [W, "short.csv"],
         msg=r"^railwelch: short\.csv: .+")
    case("railwelch: 10 MB line", [W, "longline.csv"],
         msg=r"^railwelch: longline\.csv: .+")
    case("railwelch: ragged CSV row", [W, "ragged.csv"],
         msg=r"^railwelch: ragged\.csv: .+")
    case("railwelch: one bad file among good ones",
         [W, "ok.wav", "missing.wav", "ok.csv"],
         msg=r"^railwelch: missing\.wav: .+", stdout_has=r"record: ok/ch1")
    for opt in (["--nperseg", "0"], ["--nperseg", "-5"],
                ["--nperseg", "abc"],
                ["--nperseg", "256", "--noverlap", "300"],
                ["--nperseg", "256", "--nfft", "128"],
                ["--window", "nosuch"], ["--window", "tukey:abc"],
                ["--window", "kaiser:"],
                ["--window", "hann:0.5:1"], ["--detrend", "quadratic"],
                ["--scaling", "x"], ["--average", "mode"],
                ["--confidence", "1.5"], ["--confidence", "0"],
                ["--confidence", "nan"], ["-c", "0"], ["-c", "1,,2"],
                ["-c", "1x"], ["-c", "-1"], ["--scale", "nan"],
                ["--scale", "1,,2"], ["--rate", "-1kHz"], ["--rate", "0"],
                ["--rate", "10 m"], ["--start", "-1s"], ["--start", "abc"],
                ["--start", "2", "--end", "1"], ["--meta", "novalue"],
                ["--meta", "=x"], ["--meta", "speed=fast"],
                ["--time-column", "0"], ["--bogus"]):
        case("railwelch %s: usage error" % " ".join(opt),
             [W] + opt + ["ok.wav"], status=2)
    # Without --nperseg the segment follows each file's rate (2048 at
    # 10 kHz, 8192 at 51.2 kHz): a --noverlap too long for it is an error
    # of that file.
    case("railwelch --noverlap 2048 of a 10 kHz file: its error",
         [W, "--noverlap", "2048", "ok.wav"], status=1,
         msg=r"^railwelch: ok\.wav: --noverlap 2048 must be less than "
         r"nperseg 2048 \(the default at 10000 Hz\)$")
    # -c takes a text header's channel name: a WAV has none (a data error
    # of that file, like -c 9 for a file of two channels).
    case("railwelch -c x of a WAV: no channel named x", [W, "-c", "x",
         "ok.wav"], msg=r"^railwelch: ok\.wav: no channel named 'x'$")
    # scipy's tukey takes any alpha (>= 1 is hann, <= 0 boxcar).
    case("railwelch --window tukey:2: accepted as scipy does, or refused",
         [W, "--window", "tukey:2", "ok.wav"], status={0, 2},
         finite=("psd",))
    case("railwelch --window kaiser:1000: usage error naming the window",
         [W, "--window", "kaiser:1000", "ok.wav"], status=2,
         stderr_has=r"kaiser|window")
    for opt in (["-c", "1.5"], ["-c", "1e10"], ["-c", "2,1,2"]):
        case("railwelch %s: refused" % " ".join(opt), [W] + opt + ["ok.wav"],
             status={1, 2})
    case("railwelch: channel beyond the file's", [W, "-c", "5", "ok.wav"],
         status={1, 2}, msg=r"^railwelch: (ok\.wav: )?.+")
    case("railwelch: --scale count differs from channels",
         [W, "--scale", "1,2,3", "ok.wav"], status={1, 2})
    case("railwelch: --start beyond the end", [W, "--start", "100s",
                                               "ok.wav"],
         msg=r"^railwelch: ok\.wav: .+")
    case("railwelch: unwritable store (no such folder)",
         [W, "-o", "nosuch/dir/s.h5", "ok.wav"], status={1, 2},
         stderr_has=r"nosuch/dir")
    case("railwelch: unwritable store (parent is a file)",
         [W, "-o", "ok.csv/s.h5", "ok.wav"], status={1, 2},
         stderr_has=r"ok\.csv/s\.h5", unchanged=("ok.csv",))
    case("railwelch: non-HDF5 store left byte-identical",
         [W, "-o", "store.txt", "ok.wav"],
         stderr_has=r"store\.txt", unchanged=("store.txt",))


def peaks_cases():
    P = "railpeaks"
    case("railpeaks: missing file", [P, "missing.psd"],
         msg=r"^railpeaks: missing\.psd: .+")
    case("railpeaks: not a stream", [P, "garbage.stream"],
         msg=r"^railpeaks: garbage\.stream: .+", stderr_has=r"line 1")
    case("railpeaks: binary junk on stdin", [P],
         stdin=open("garbage.bin", "rb").read(),
         msg=r"^railpeaks: (-|stdin|<stdin>): .+", stderr_has=r"line \d+")
    case("railpeaks: a row too short", [P, "bad-row.stream"],
         msg=r"^railpeaks: bad-row\.stream: .+", stderr_has=r"line 6")
    case("railpeaks: blank first line then a bad row",
         [P, "blank-first.stream"], stderr_has=r"line 7")
    case("railpeaks: stream version 2", [P, "v2.stream"],
         stderr_has=r"line 1")
    case("railpeaks: no freq_hz column", [P, "no-freq.stream"],
         msg=r"^railpeaks: no-freq\.stream: .+")
    case("railpeaks: NaN in the PSD", [P, "nan-psd.stream"],
         status={0, 1}, finite=("freq_hz", "level_db", "prominence_db"))
    case("railpeaks: negative PSD value", [P, "neg-psd.stream"],
         status={0, 1}, finite=("freq_hz", "level_db", "prominence_db"))
    case("railpeaks: a WAV file instead of a stream", [P, "ok.wav"],
         msg=r"^railpeaks: ok\.wav: .+")
    case("railpeaks: one bad stream among good ones",
         [P, "ok.psd", "garbage.stream"], needs=("railwelch",),
         msg=r"^railpeaks: garbage\.stream: .+", stdout_has=r"table: peaks")
    for opt in (["--band", "1000:400"], ["--band", "400"],
                ["--band", "a:b"], ["--band", "400:400"],
                ["--prominence", "x"], ["--prominence", "nan"],
                ["--max", "-1"], ["--max", "x"], ["--distance", "-5"],
                ["--wlen", "-1"], ["--bogus"]):
        case("railpeaks %s: usage error" % " ".join(opt),
             [P] + opt + ["ok.psd"], status=2)
    case("railpeaks: non-HDF5 store left byte-identical",
         [P, "-o", "store.txt", "ok.psd"], needs=("railwelch",),
         stderr_has=r"store\.txt", unchanged=("store.txt",))


def match_cases():
    M = "railmatch"
    case("railmatch: no speed anywhere", [M, "peaks-nospeed.stream"],
         status={1, 2}, stderr_has=r"(?i)speed")
    case("railmatch: not a stream", [M, "--speed", "60km/h",
                                     "garbage.stream"],
         msg=r"^railmatch: garbage\.stream: .+", stderr_has=r"line 1")
    case("railmatch: binary junk on stdin", [M, "--speed", "60km/h"],
         stdin=open("garbage.bin", "rb").read(),
         msg=r"^railmatch: (-|stdin|<stdin>): .+")
    case("railmatch: peaks without band metadata", [M, "--speed", "60km/h",
                                                    "peaks-nospeed.stream"],
         status={0, 1, 2})
    case("railmatch: speed beyond critical", [M, "--speed", "3000m/s",
                                              "--band", "400:1000",
                                              "peaks-nospeed.stream"],
         status={1, 2}, stderr_has=r"(?i)critical")
    case("railmatch: negative stiffness", [M, "--speed", "60km/h", "--set",
                                           "s=-1", "peaks-nospeed.stream"],
         status={1, 2}, stderr_has=r"\bs\b")
    case("railmatch: unknown parameter", [M, "--speed", "60km/h", "--set",
                                          "nosuch=1", "peaks-nospeed.stream"],
         status={1, 2}, stderr_has=r"nosuch")
    case("railmatch: parameter file with a negative stiffness",
         [M, "--speed", "60km/h", "--track", "bad.params",
          "peaks-nospeed.stream"], status={1, 2}, stderr_has=r"bad\.params")
    case("railmatch: garbage parameter file",
         [M, "--speed", "60km/h", "--track", "garbage.params",
          "peaks-nospeed.stream"], status={1, 2},
         stderr_has=r"garbage\.params")
    case("railmatch: missing train file",
         [M, "--speed", "60km/h", "--train", "nosuch.params",
          "peaks-nospeed.stream"], status={1, 2}, stderr_has=r"nosuch")
    case("railmatch: zero damping: a message or finite numbers",
         [M, "--speed", "60km/h", "--set", "eta_s=0", "--set", "eta_rail=0",
          "peaks-nospeed.stream"], status={0, 1, 2},
         msg=r"^railmatch: .+", finite=("freq_hz",))
    for opt in (["--speed", "x"], ["--speed", "-5m/s"], ["--speed", "nan"],
                ["--tolerance", "x"], ["--tolerance", "-1"],
                ["--band", "1000:400"], ["--spacing", "-2"],
                ["--spacing", "0"], ["--max-spacing", "-1"],
                ["--min-eta", "x"], ["--set", "novalue"], ["--bogus"]):
        case("railmatch %s: usage error" % " ".join(opt),
             [M, "--speed", "60km/h"] + opt + ["peaks-nospeed.stream"],
             status=2)
    case("railmatch: non-HDF5 store left byte-identical",
         [M, "--speed", "60km/h", "-o", "store.txt", "ok.peaks"],
         needs=("railwelch", "railpeaks"),
         stderr_has=r"store\.txt", unchanged=("store.txt",))


def model_cases():
    R = "railmodel"
    fin = ("re", "im", "k1_re", "k1_im", "k2_re", "k2_im", "k3_re", "k3_im",
           "k4_re", "k4_im", "eta_r_mag", "eta_r_arg", "psd", "freq_hz")
    # Numerical edge cases: a clear error or finite numbers, never NaN.
    for sub in ("receptance", "poles", "eta"):
        for desc, opt in (
                ("frequency 0", ["--freq", "0"]),
                ("frequency 1e-6 Hz", ["--freq", "1e-6"]),
                ("frequency 1 MHz", ["--freq", "1e6"]),
                ("speed 0", ["--speed", "0", "--freq", "500"]),
                ("speed 0.999 of critical", ["--speed", "%.6gm/s" % (
                    0.999 * VCR), "--freq", "10:1000:10"]),
                ("speed beyond critical", ["--speed", "%.6gm/s" % (2 * VCR),
                                           "--freq", "500"]),
                ("very soft pads", ["--set", "s=1", "--freq", "1:1000:37"]),
                ("very stiff pads", ["--set", "s=1e13",
                                     "--freq", "1:1000:37"]),
                ("zero damping", ["--set", "eta_s=0", "--set", "eta_rail=0",
                                  "--freq", "1:2000:13"]),
                ("zero track damping only", ["--set", "eta_s=0",
                                             "--freq", "1:2000:13"]),
                ("negative stiffness", ["--set", "s=-1"]),
                ("NaN parameter", ["--set", "EI=nan"]),
                ("zero mass", ["--set", "rhoA=0"])):
            case("railmodel %s, %s: an error or finite numbers" % (sub, desc),
                 [R, sub] + opt, status={0, 1, 2}, msg=r"^railmodel: .+",
                 finite=fin)
    case("railmodel predict zero damping", [R, "predict", "--spacing", "2.5",
                                            "--set", "eta_s=0", "--set",
                                            "eta_rail=0"],
         status={0, 1, 2}, msg=r"^railmodel: .+",
         finite=("freq_hz", "eta_r_mag", "amplification"))
    case("railmodel forces near 0 Hz", [R, "forces", "--wheels", "vehicle",
                                        "--freq", "0.001,0.01,0.1"],
         status={0, 1, 2}, msg=r"^railmodel: .+", finite=("psd",))
    for opt in (["nosuch"], ["receptance", "--freq", "1000:1:1"],
                ["receptance", "--freq", "1:2:0"],
                ["receptance", "--freq", "0:1e9:1"],
                ["receptance", "--xi", "a,b"],
                ["forces", "--excitation", "active:9", "--wheels", "2"],
                ["forces", "--excitation", "sometimes"],
                ["forces", "--wheels", "0"], ["eta", "--spacing", "-1"],
                ["predict", "--band", "1000:400"], ["poles", "--bogus"],
                []):
        case("railmodel %s: usage error" % " ".join(opt) if opt else
             "railmodel without a subcommand: usage error", [R] + opt,
             status=2)
    case("railmodel receptance --freq -5: refused", [R, "receptance",
                                                     "--freq", "-5"],
         status={1, 2})
    case("railmodel: missing track file", [R, "poles", "--track",
                                           "nosuch.params"],
         status={1, 2}, stderr_has=r"nosuch")
    case("railmodel: garbage track file", [R, "poles", "--track",
                                           "garbage.params"],
         status={1, 2}, stderr_has=r"garbage\.params")


def synth_cases():
    S = "railsynth"
    case("railsynth: no output file", [S], status=2)
    case("railsynth: unwritable output", [S, "-d", "1", "--noise", "0.1",
                                          "--full-scale", "1",
                                          "nosuch/dir/x.wav"],
         msg=r"^railsynth: nosuch/dir/x\.wav: .+")
    for opt in (["-d", "-1"], ["-d", "0"], ["-r", "0"], ["-r", "-10kHz"],
                ["-c", "0"], ["--tone", "x"], ["--tone", "500"],
                ["--noise", "-1"], ["--resonance", "500:0:1"],
                ["--passage", "5:1"], ["-E", "pcm7"], ["-f", "mp9"],
                ["--colour", "plaid"], ["--bogus"]):
        case("railsynth %s: usage error" % " ".join(opt),
             [S, "--full-scale", "2"] + opt + ["x.wav"], status=2)
    case("railsynth: missing --psd file", [S, "--psd", "nosuch.psd", "-d",
                                           "1", "--full-scale", "1",
                                           "x.wav"],
         status={1, 2}, stderr_has=r"nosuch\.psd")
    case("railsynth: garbage --psd file", [S, "--psd", "garbage.stream",
                                           "-d", "1", "--full-scale", "1",
                                           "x.wav"],
         status={1, 2}, stderr_has=r"garbage\.stream")
    case("railsynth: clipping refused", [S, "-d", "1", "--tone", "100:5",
                                         "--full-scale", "1", "x.wav"],
         status={1, 2}, stderr_has=r"(?i)clip|full.scale")


def store_cases():
    T = "railstore"
    case("railstore ls: missing store", [T, "ls", "nosuch.h5"],
         msg=r"^railstore: nosuch\.h5: .+")
    case("railstore ls: non-HDF5 file left byte-identical",
         [T, "ls", "notes.txt"], msg=r"^railstore: notes\.txt: .+",
         unchanged=("notes.txt",))
    case("railstore put: non-HDF5 store left byte-identical",
         [T, "put", "notes.txt", "ok.psd"], needs=("railwelch",),
         stderr_has=r"notes\.txt", unchanged=("notes.txt",))
    case("railstore check: garbage file", [T, "check", "garbage.bin"],
         msg=r"^railstore: garbage\.bin: .+", unchanged=("garbage.bin",))
    case("railstore export: unknown record",
         [T, "export", "survey.h5", "nosuch/ch9"], needs=("railwelch",),
         msg=r"^railstore: .+: .+")
    case("railstore put: a garbage stream", [T, "put", "survey.h5",
                                             "garbage.stream"],
         needs=("railwelch",), msg=r"^railstore: garbage\.stream: .+")
    case("railstore: unknown command", [T, "frobnicate", "survey.h5"],
         status=2)
    case("railstore: no command", [T], status=2)


def plot_cases():
    L = "railplot"
    case("railplot: missing store", [L, "-o", "x.png", "nosuch.h5"],
         msg=r"^railplot: nosuch\.h5: .+")
    case("railplot: garbage input", [L, "-o", "x.png", "garbage.bin"],
         msg=r"^railplot: garbage\.bin: .+")
    case("railplot: unknown output format", [L, "-o", "x.bmp9", "ok.psd"],
         status={1, 2})
    case("railplot: unwritable output", [L, "-o", "nosuch/dir/x.png",
                                         "ok.psd"],
         msg=r"^railplot: nosuch/dir/x\.png: .+")


def every_tool_cases():
    for t in TOOLS:
        case("%s --bogus-option: usage error" % t, [t, "--bogus-option"],
             status=2)
        case("%s -V" % t, [t, "-V"], status=0, stdout_has=t)
        case("%s --help" % t, [t, "--help"], status=0,
             stdout_has=r"(?i)usage")


# ------------------------------------------------ pipes and interruptions

def pipe_cases():
    """railwelch big.wav | head -1, and railwelch | railpeaks | head -1."""
    for desc, first, ignore in (
            ("railwelch big.wav | head -1 ends quietly", "railwelch", False),
            ("railpeaks big.psd | head -1 ends quietly", "railpeaks", False),
            ("railwelch big.wav | head -1 with SIGPIPE ignored: stops "
             "promptly", "railwelch", True)):
        if not available(first) or not os.path.exists("big.wav"):
            skip(desc, "%s or big.wav missing" % first)
            continue
        if first == "railpeaks":
            if not os.path.exists("big.psd"):
                st, out, _, _ = execute(["railwelch", "--nperseg", "65536",
                                         "big.wav"])
                write("big.psd", out)
            argv = ["railpeaks", "--band", "0:5000", "--prominence", "0",
                    "big.psd"]
        else:
            argv = ["railwelch", "--nperseg", "65536", "big.wav"]

        def pre(ignore=ignore):
            signal.signal(signal.SIGPIPE, signal.SIG_IGN if ignore
                          else signal.SIG_DFL)
        p = subprocess.Popen(railtest.command(argv), stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, preexec_fn=pre)
        line = p.stdout.readline()
        p.stdout.close()       # what head does after its line
        try:
            err = p.stderr.read()
            st = p.wait(timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
            tap.ok(False, desc, "still running after %d s" % TIMEOUT)
            continue
        err = err.decode(errors="replace")
        if ignore:
            good = st in (0, 1) and err.count("\n") <= 1 and \
                not CRASH.search(err)
        else:
            good = st in (0, -signal.SIGPIPE) and err == ""
        tap.ok(good and line.startswith(b"# rail-stream 1"), desc,
               "status %s, first line %r, stderr %r" % (st, line, err))


def sigint_store_cases():
    """SIGINT at several moments of a store write: the store stays readable
    and every record stored before is intact."""
    desc = "SIGINT during railwelch -o leaves the store as it was"
    # (under valgrind, every third moment only: each run is slow)
    if not (available("railwelch") and available("railstore")
            and os.path.exists("big.wav")):
        skip(desc, "railwelch, railstore or big.wav missing")
        return
    shutil.copy("ok.wav", "first.wav")
    st, _, err, _ = execute(["railwelch", "-o", "sig.h5", "first.wav"])
    if st != 0:
        tap.ok(False, desc, "could not make the store: %s" % err)
        return

    def snapshot():
        st, out, err, _ = execute(["railstore", "export", "-a", "sig.h5"])
        if st != 0:
            raise RuntimeError("railstore export -a: %s" % err.decode(
                errors="replace"))
        return [b for b in out.split(b"# rail-stream 1\n")
                if b"# record: first/" in b]
    before = snapshot()
    # How long one uninterrupted write takes, to interrupt inside it.
    t0 = time.time()
    execute(["railwelch", "-o", "timing.h5", "big.wav"])
    span = time.time() - t0
    problems = []
    if not before:
        problems.append("no first.wav record in the fresh store")
    fracs = (0.02, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.97)
    for frac in fracs[1::3] if WRAPPED else fracs:
        delay = frac * span
        p = subprocess.Popen(railtest.command(
            ["railwelch", "-o", "sig.h5", "big.wav"]),
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        time.sleep(delay)
        p.send_signal(signal.SIGINT)
        try:
            p.communicate(timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
            problems.append("no exit %g s after SIGINT" % TIMEOUT)
        st, _, err, _ = execute(["railstore", "check", "sig.h5"])
        if st != 0:
            problems.append("after SIGINT at %g s: railstore check %d: %s"
                            % (delay, st, err.decode(errors="replace")))
            break
        try:
            now = snapshot()
        except Exception as e:
            problems.append("after SIGINT at %g s: h5py: %s" % (delay, e))
            break
        if now != before:
            problems.append("after SIGINT at %g s: first.wav's record "
                            "changed" % delay)
            break
    tap.ok(not problems, desc, "\n".join(problems))


def main():
    global VCR
    scratch = tempfile.mkdtemp(prefix="rail-bad-input-")
    os.chdir(scratch)
    try:
        # The critical speed of Table 1's track on a Winkler foundation
        # (Euler-Bernoulli): (4 EI s / rhoA^2)^(1/4); the Timoshenko value
        # is a little lower, so 2x is beyond it and 0.999x near it or past.
        EI, s, rhoA = 6.42e6, 40e6 / 0.6, 60.0
        VCR = (4 * EI * s / rhoA ** 2) ** 0.25
        fixtures()
        welch_cases()
        peaks_cases()
        match_cases()
        model_cases()
        synth_cases()
        store_cases()
        plot_cases()
        every_tool_cases()
        flush()
        pipe_cases()
        sigint_store_cases()
    finally:
        os.chdir("/")
        shutil.rmtree(scratch, ignore_errors=True)
    tap.done()


VCR = 0.0
if __name__ == "__main__":
    main()
