"""What each tool loads at its start: the shared libraries that its ELF
file NEEDs (readelf -d), against what the tool uses (issue 22: every
shared library costs every start its mappings, relocations and page
faults).  The tools but railplot need only the C library and libm, and
libgcc_s (LAPACK's Fortran run-time unwinds through it).  libsndfile and
the codec libraries under it are opened at the first sound file
(lib/core/sndload.c), so no tool NEEDs it, and railsynth and railwelch
still write and read sound files through it.  The tools that never
store (railsynth, railmodel) link no store and no HDF5 (nm: no H5
function in them): the store registers its commit to the disk for the
tool's end when it first writes (lib/core/finish.c), so that each writer
of a pipeline into a store still ends with its syncfs(2) (strace).  HDF5, FFTW and LAPACKE
(with LAPACK, BLAS and the Fortran run-time) are linked in when this
machine has their static archives (looked for here with cc
-print-file-name and pkg-config, not with meson's answer) and the build
did not turn it off (-Dhdf5_static, -Dmath_static: RAIL_HDF5_STATIC and
RAIL_MATH_STATIC); then no tool, railplot neither, may load the shared
ones.  The drawing libraries (PLplot, or cairo and librsvg)
are railplot's alone: meson links with --as-needed, and a tool that
references no drawing function must not load them."""
import os
import re
import shutil
import subprocess
import tempfile

import numpy as np

from railtest import Tap, parse_stream, program, tool

t = Tap()
READELF = program("readelf")
CC = os.environ.get("RAIL_CC", "cc")
PKG = os.environ.get("RAIL_PKG_CONFIG", "pkg-config")
# The archives that make each of them static, and the option that may turn
# it off.
ARCHIVES = {
    "hdf5": (["libhdf5.a", "libhdf5_hl.a"], "RAIL_HDF5_STATIC"),
    "fftw3": (["libfftw3.a"], "RAIL_MATH_STATIC"),
    "lapacke": (["liblapacke.a", "liblapack.a", "libblas.a",
                 "libgfortran.a", "libquadmath.a"], "RAIL_MATH_STATIC"),
}


def archive(name):
    """Whether the compiler or HDF5's pkg-config folder has NAME."""
    p = subprocess.run([CC, "-print-file-name=" + name],
                       stdout=subprocess.PIPE).stdout.decode().strip()
    if os.path.isabs(p) and os.path.exists(p):
        return True
    L = subprocess.run([PKG, "--libs-only-L", "hdf5"], stdout=subprocess.PIPE,
                       stderr=subprocess.DEVNULL).stdout.decode().split()
    return any(os.path.exists(os.path.join(d[2:], name)) for d in L
               if d.startswith("-L"))


static = {k for k, (names, opt) in ARCHIVES.items()
          if os.environ.get(opt, "auto") != "disabled"
          and all(archive(n) for n in names)}

BASE = {"libc", "libm", "ld-linux-x86-64", "libgcc_s", "libpthread", "libdl"}
# A sanitizer build's run-times (b_sanitize, RAIL_SANITIZE).
if os.environ.get("RAIL_SANITIZE", "none") not in ("", "none"):
    BASE |= {"libasan", "libubsan", "liblsan", "libtsan", "libstdc++"}
# The shared libraries that a static archive replaces (the key), each with
# those it brings.
REPLACED = {
    "hdf5": {"libhdf5", "libhdf5_hl", "libhdf5_serial", "libhdf5_serial_hl",
             "libsz", "libaec", "libcurl"},
    "fftw3": {"libfftw3"},
    "lapacke": {"liblapacke", "liblapack", "libblas", "libgfortran",
                "libquadmath", "libtmglib", "libopenblas"},
}
# What each tool may load beyond BASE when nothing came static (a shared
# library's own dependencies are not NEEDED by the tool: the shared HDF5
# is libhdf5_serial and libhdf5_serial_hl here, whatever they bring).
USES = {
    "railwelch": REPLACED["fftw3"] | REPLACED["hdf5"] | {"libz"},
    "railsynth": REPLACED["fftw3"] | REPLACED["lapacke"],
    "railpeaks": REPLACED["fftw3"] | REPLACED["hdf5"],
    "railmatch": REPLACED["lapacke"] | REPLACED["fftw3"] | REPLACED["hdf5"],
    "railfit": REPLACED["lapacke"] | REPLACED["fftw3"] | REPLACED["hdf5"],
    "railmodel": REPLACED["lapacke"] | REPLACED["fftw3"] | REPLACED["hdf5"],
    # The report's waterfall is a PNG inside its SVG (fig_image.c deflates
    # it with zlib); its pictures are SVG only: never librsvg, cairo, glib.
    "railreport": REPLACED["lapacke"] | REPLACED["fftw3"] | REPLACED["hdf5"]
    | {"libz"},
    "railstore": REPLACED["hdf5"] | {"libz"},
}
def needed(path):
    out = subprocess.run([READELF, "-d", path], stdout=subprocess.PIPE,
                         check=True).stdout.decode()
    libs = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out)
    # libfoo.so.3 -> libfoo; ld-linux-x86-64.so.2 -> ld-linux-x86-64
    return {re.sub(r"\.so(\.[0-9]+)*$", "", x) for x in libs}


banned = set()
for k in static:
    banned |= REPLACED.get(k, set())
print("# static archives here, not turned off: %s"
      % (", ".join(sorted(static)) or "none"))
for name in sorted(USES) + ["railplot"]:
    path = tool(name)
    if not os.path.exists(path):
        t.ok(False, "%s: built" % name)
        continue
    libs = needed(path)
    bad = libs & banned
    t.ok(not bad, "%s loads none of the shared libraries that came static"
         % name, "loads %s" % ", ".join(sorted(bad)))
    if name == "railplot":
        continue
    allowed = BASE | USES[name]
    extra = libs - allowed
    t.ok(not extra, "%s loads only what it uses (%s)" % (
        name, ", ".join(sorted(libs))), "also %s" % ", ".join(sorted(extra)))
    t.ok("libc" in libs, "%s: its NEEDED entries are read (libc among "
         "them)" % name)
    t.ok("libsndfile" not in libs, "%s NEEDs no libsndfile" % name)

# The library opened when it is used: a FLAC and a WAV written by
# railsynth, read back by railwelch (a tone at 1 kHz, its PSD's peak).
tmp = tempfile.mkdtemp(prefix="tool_links.")
for ext in ("flac", "wav"):
    out = os.path.join(tmp, "tone." + ext)
    p = subprocess.run([tool("railsynth"), "-d", "1", "--full-scale", "1",
                        "-E", "pcm16", "--tone", "1000:0.5", out],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    t.ok(p.returncode == 0 and os.path.getsize(out) > 1000,
         "railsynth writes %s through the libsndfile it opens" % ext,
         p.stderr.decode())
    p = subprocess.run([tool("railwelch"), out], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE)
    blocks = [b for b in parse_stream(p.stdout.decode())
              if b.table == "psd"] if p.returncode == 0 else []
    peak = None
    if len(blocks) == 1:
        f, v = blocks[0].col("freq_hz"), blocks[0].col("psd")
        peak = f[int(np.argmax(v))]
    t.ok(peak is not None and abs(peak - 1000) <= 2 * (f[1] - f[0]),
         "railwelch reads it back: its PSD peaks at 1 kHz", "exit %d, "
         "peak %s, %s" % (p.returncode, peak, p.stderr.decode()))

# No store in the tools that never store, and none of HDF5.
NM = program("nm")
for name in ("railsynth", "railmodel"):
    syms = subprocess.run([NM, tool(name)], stdout=subprocess.PIPE,
                          check=True).stdout.decode().split("\n")
    h5 = [x for x in syms if re.search(r" T (H5\w+|rail_store_\w+)$", x)]
    t.ok(not h5 and any(x.endswith(" T main") for x in syms),
         "%s links neither the store nor HDF5" % name,
         "%d such functions, e.g. %s" % (len(h5), h5[:3]))

# Each writer of a pipeline into a store still flushes it to the disk at
# its end: one syncfs(2) at least in each of the three tools.
STRACE = program("strace")
wav = os.path.join(tmp, "tone.wav")
log = os.path.join(tmp, "strace")
cmd = ("%s -o %s --meta speed=60km/h %s | %s | %s > /dev/null" % (
    tool("railwelch"), os.path.join(tmp, "s.h5"), wav, tool("railpeaks"),
    tool("railmatch")))
# -ff: a log of its own for each process (log.PID), whose lines are whole.
# (LeakSanitizer cannot work under ptrace: off for this run.)
env = dict(os.environ, ASAN_OPTIONS=os.environ.get("ASAN_OPTIONS", "") +
           ":detect_leaks=0")
p = subprocess.run([STRACE, "-ff", "-qq", "-e", "trace=execve,syncfs", "-o",
                    log, "sh", "-c", cmd], stdout=subprocess.PIPE,
                   stderr=subprocess.PIPE, env=env)
pids, synced = {}, set()
for f in os.listdir(tmp):
    if not f.startswith("strace."):
        continue
    pid = f.split(".", 1)[1]
    for line in open(os.path.join(tmp, f), errors="replace"):
        m = re.match(r'execve\("[^"]*/(rail\w+)".* = 0$', line.strip())
        if m:
            pids[pid] = m.group(1)
        if re.match(r"syncfs\(\d+\)\s+= 0", line):
            synced.add(pid)
who = {v: k for k, v in pids.items()}
t.ok(p.returncode == 0 and all(x in who and who[x] in synced for x in
                               ("railwelch", "railpeaks", "railmatch")),
     "railwelch -o, railpeaks and railmatch into a store: each ends with "
     "its syncfs", "exit %d, %s; tools %s, synced %s" % (
         p.returncode, p.stderr.decode()[-500:], pids, sorted(synced)))
shutil.rmtree(tmp)
t.done()
