"""Shared helpers for railtools' Python tests: where the tools are, running
them, reading the rail stream independently of the C reader, and TAP output
that meson counts."""

import os
import shlex
import shutil
import struct
import subprocess
import sys
import zlib
from urllib.parse import unquote_to_bytes

import numpy as np

BUILD = os.environ.get("RAIL_BUILD", "build")
SRC = os.environ.get("RAIL_SRC", ".")


def tool(name):
    """Path of a built tool (tools/NAME in the build tree)."""
    return os.path.join(BUILD, "tools", name)


# Every program outside the build tree that a test, a bench or a .ci script
# calls, and the Debian package that brings it.  tests/lib/programs.py
# checks that the suites call no other and that each package is in
# .ci/packages (or is part of every Debian system), so that a program
# installed by hand on one machine cannot hide a missing install step.
PROGRAMS = {
    "apt-get": "apt", "awk": "mawk", "c++": "build-essential",
    "cc": "build-essential",
    "chromium": "chromium", "clang": "clang", "convert": "imagemagick",
    "dpkg-query": "dpkg",
    "groff": "groff-base", "mandoc": "mandoc",
    "meson": "meson", "mount": "mount", "nm": "binutils",
    "ninja": "ninja-build", "parallel": "parallel",
    "pkg-config": "pkg-config", "readelf": "binutils",
    "strace": "strace", "umount": "mount", "valgrind": "valgrind",
    "ldd": "libc-bin", "munged": "munge",
    # Slurm's daemons and clients; slurm-wlm brings them all.
    "sbatch": "slurm-wlm", "scancel": "slurm-wlm", "sinfo": "slurm-wlm",
    "slurmctld": "slurm-wlm",
    "slurmd": "slurm-wlm", "squeue": "slurm-wlm",
}


# Where Debian's packages put programs.  /usr/local, ~/.local and the like
# hold what was installed by hand (a stand-in for ImageMagick's convert
# among them on the machines this was written on), so they are not looked in.
SYSTEM_PATH = "/usr/sbin:/usr/bin:/sbin:/bin"


def program(name):
    """The path of an outside program the tests need.  A missing one ends
    the test with one line naming the Debian package to add (a failure, not
    a traceback or a silent skip)."""
    path = shutil.which(name, path=SYSTEM_PATH)
    if path is None:
        pkg = PROGRAMS.get(name)
        hint = ("install Debian package %s (and list it in .ci/packages)" % pkg
                if pkg else "add it and its Debian package to PROGRAMS in "
                "tests/railtest.py and to .ci/packages")
        print("Bail out! program %s not found: %s" % (name, hint))
        sys.stdout.flush()
        sys.stderr.write("tests: program %s not found: %s\n" % (name, hint))
        sys.exit(1)
    return path


def command(args):
    """args with a tool name resolved to the build tree and, for a built
    tool, prefixed by $RAIL_TOOL_WRAPPER (e.g. valgrind; tests/run)."""
    args = list(args)
    if not os.path.sep in str(args[0]) and os.path.exists(tool(args[0])):
        args[0] = tool(args[0])
    elif not os.path.sep in str(args[0]):
        args[0] = program(args[0])
    wrapper = os.environ.get("RAIL_TOOL_WRAPPER")
    if wrapper and os.path.dirname(os.path.abspath(str(args[0]))) == \
            os.path.abspath(tool("")).rstrip(os.path.sep):
        args = shlex.split(wrapper) + args
    return args


def run(args, input=None, expect=None, env=None, timeout=600):
    """Run a command (args[0] may be a tool name); returns CompletedProcess
    with bytes stdout/stderr.  expect: required exit status, or None."""
    args = command(args)
    if os.environ.get("RAIL_TOOL_WRAPPER"):
        timeout *= 20
    if isinstance(input, str):
        input = input.encode()
    p = subprocess.run(args, input=input, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, env=env, timeout=timeout)
    if expect is not None and p.returncode != expect:
        raise AssertionError("%s exited %d, expected %d\nstderr: %s" % (
            " ".join(map(str, args)), p.returncode, expect,
            p.stderr.decode(errors="replace")))
    return p


def one_pass_store(d):
    """A store in folder d of one pass measured and analysed as in the
    field (railsynth --model at 60 km/h over a 30 mm corrugation, then
    railwelch -o | railpeaks | railmatch): a PSD with peaks and predictions
    for the picture tests.  Returns the store's path."""
    store = os.path.join(d, "survey.h5")
    wav = os.path.join(d, "pass2.flac")
    run(["railsynth", "-d", "6s", "--model", "--speed", "60km/h",
         "--corrugation", "30mm:1um", "--noise", "0.3:pink", "--full-scale",
         "1000", "-s", "2", wav], expect=0)
    sh = "%s | %s | %s" % (
        " ".join(command(["railwelch", "-q", "--meta", "speed=60km/h", "-o",
                          store, wav])),
        " ".join(command(["railpeaks"])), " ".join(command(["railmatch"])))
    subprocess.run(sh, shell=True, check=True, stdout=subprocess.DEVNULL)
    return store


class Block:
    def __init__(self):
        self.meta = {}
        self.columns = []
        self.units = []
        self.rows = []

    @property
    def table(self):
        return self.meta.get("table")

    @property
    def record(self):
        return self.meta.get("record")

    def array(self):
        return np.array(self.rows, dtype=float).reshape(-1, len(self.columns))

    def col(self, name):
        return self.array()[:, self.columns.index(name)]


def block_text(table, record, cols, units, rows, meta=()):
    """One rail-stream block as text: metadata (key, value) pairs, then
    the columns and rows in %.17g."""
    s = "# rail-stream 1\n# table: %s\n# record: %s\n" % (table, record)
    for k, v in meta:
        s += "# %s: %s\n" % (k, v)
    s += "# columns: %s\n# units: %s\n" % ("\t".join(cols), "\t".join(units))
    for r in rows:
        s += "\t".join("%.17g" % v for v in r) + "\n"
    return s


def parse_stream(text):
    """Parse rail-stream text with Python only (an independent reader)."""
    if isinstance(text, bytes):
        text = text.decode()
    blocks = []
    cur = None
    for line in text.split("\n"):
        if line == "# rail-stream 1":
            cur = Block()
            blocks.append(cur)
            continue
        if not line.strip():
            continue
        if cur is None:
            raise ValueError("data before '# rail-stream 1': %r" % line)
        if line.startswith("#"):
            if ":" not in line:
                continue
            key, value = line[1:].split(":", 1)
            key = key.strip()
            if key == "columns":
                cur.columns = [c.strip() for c in value[1:].split("\t")]
            elif key == "units":
                cur.units = [u.strip() for u in value[1:].split("\t")]
            elif key in ("table", "record"):
                cur.meta[key] = value.strip()
            else:
                # Values are %XX-escaped, names are not (rail-stream(5)).
                cur.meta[key] = unquote_to_bytes(value.strip()).decode(
                    "utf-8", "surrogateescape")
            continue
        cur.rows.append([float(x) for x in line.split("\t")])
    return blocks


class Tap:
    """TAP output: meson counts each check; exit status is the verdict."""

    def __init__(self):
        self.n = 0
        self.failed = 0

    def ok(self, cond, desc, detail=None):
        self.n += 1
        # A description is one TAP line: what follows a newline in it (a
        # tool's stderr quoted whole) goes on as comment lines.
        desc, *more = str(desc).split("\n")
        if cond:
            print("ok %d - %s" % (self.n, desc))
        else:
            self.failed += 1
            print("not ok %d - %s" % (self.n, desc))
        for line in more:
            print("#   " + line)
        if not cond and detail is not None:
            for line in str(detail).splitlines():
                print("#   " + line)
        sys.stdout.flush()
        return cond

    def close(self, a, b, rtol, desc, atol=0.0):
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        if a.shape != b.shape:
            return self.ok(False, desc, "shapes %s and %s" % (a.shape, b.shape))
        err = np.abs(a - b)
        tol = atol + rtol * np.abs(b)
        good = bool(np.all(err <= tol))
        worst = "" if a.size == 0 else "worst at %d: got %.17g expected %.17g" % (
            int(np.argmax(err - tol)), a.flat[int(np.argmax(err - tol))],
            b.flat[int(np.argmax(err - tol))])
        return self.ok(good, desc, worst)

    def done(self):
        print("1..%d" % self.n)
        sys.exit(1 if self.failed else 0)


_ADVANCE = {}


def _font_advances(path="/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"):
    """{code point: advance in em} of a TrueType font, read from its cmap
    (format 4) and hmtx tables: the widths the font itself gives."""
    if path in _ADVANCE:
        return _ADVANCE[path]
    data = open(path, "rb").read()
    ntab = struct.unpack(">H", data[4:6])[0]
    tab = {}
    for i in range(ntab):
        tag, _, off, ln = struct.unpack(">4sIII", data[12 + 16 * i:28 + 16 * i])
        tab[tag] = (off, ln)
    upem = struct.unpack(">H", data[tab[b"head"][0] + 18:tab[b"head"][0] + 20])[0]
    nhm = struct.unpack(">H", data[tab[b"hhea"][0] + 34:tab[b"hhea"][0] + 36])[0]
    hm = tab[b"hmtx"][0]
    adv = [struct.unpack(">H", data[hm + 4 * i:hm + 4 * i + 2])[0] for i in range(nhm)]
    co = tab[b"cmap"][0]
    nsub = struct.unpack(">H", data[co + 2:co + 4])[0]
    cmap = {}
    for i in range(nsub):
        pid, eid, off = struct.unpack(">HHI", data[co + 4 + 8 * i:co + 12 + 8 * i])
        st = co + off
        if struct.unpack(">H", data[st:st + 2])[0] != 4 or pid != 3:
            continue
        seg = struct.unpack(">H", data[st + 6:st + 8])[0] // 2
        ends = struct.unpack(">%dH" % seg, data[st + 14:st + 14 + 2 * seg])
        b = st + 16 + 2 * seg
        starts = struct.unpack(">%dH" % seg, data[b:b + 2 * seg])
        deltas = struct.unpack(">%dh" % seg, data[b + 2 * seg:b + 4 * seg])
        ro = b + 4 * seg
        roffs = struct.unpack(">%dH" % seg, data[ro:ro + 2 * seg])
        for k in range(seg):
            for c in range(starts[k], ends[k] + 1):
                if c == 0xFFFF:
                    continue
                if roffs[k] == 0:
                    g = (c + deltas[k]) & 0xFFFF
                else:
                    a = ro + 2 * k + roffs[k] + 2 * (c - starts[k])
                    g = struct.unpack(">H", data[a:a + 2])[0]
                    g = (g + deltas[k]) & 0xFFFF if g else 0
                if g:
                    cmap[c] = adv[min(g, nhm - 1)] / upem
        break
    _ADVANCE[path] = cmap
    return cmap


def text_width(s, size):
    """The advance of s at size px in DejaVu Sans (the pictures' font), from
    the font file; a glyph it lacks (CJK, from WenQuanYi) as one em."""
    adv = _font_advances()
    return size * sum(adv.get(ord(ch), 1.0) for ch in s)


def svg_texts(path_or_text):
    """The <text> elements of an SVG picture: dicts of text, x, y, size,
    rot (degrees, counter-clockwise), anchor and style."""
    import re
    s = path_or_text
    if not s.lstrip().startswith("<"):
        s = open(path_or_text, encoding="utf-8").read()
    out = []
    for attrs, body in re.findall(r"<text ([^>]*)>(.*?)</text>", s, re.S):
        a = dict(re.findall(r'([\w-]+)="([^"]*)"', attrs))
        rot = re.search(r"rotate\((-?[\d.]+)", a.get("transform", ""))
        body = (body.replace("&lt;", "<").replace("&gt;", ">")
                .replace("&quot;", '"').replace("&#39;", "'").replace("&amp;", "&"))
        out.append(dict(text=body, x=float(a["x"]), y=float(a["y"]),
                        size=float(a.get("font-size", "13")),
                        rot=-float(rot.group(1)) if rot else 0.0,
                        anchor=a.get("text-anchor", "start"),
                        style=a.get("style", "")))
    return out


def text_box(t):
    """The box (x0, x1, y0, y1) px that a text of svg_texts covers: its
    advance along (text_width), from 0.8 of its size above the baseline to
    0.25 below, turned with it (0 or 90 degrees)."""
    w = text_width(t["text"], t["size"])
    a = {"start": 0, "middle": 0.5, "end": 1}[t["anchor"]]
    up, dn = 0.8 * t["size"], 0.25 * t["size"]
    if t["rot"] == 90:
        return (t["x"] - up, t["x"] + dn, t["y"] - (1 - a) * w, t["y"] + a * w)
    return (t["x"] - a * w, t["x"] + (1 - a) * w, t["y"] - up, t["y"] + dn)


def plot_suppressions():
    """Under LeakSanitizer, suppress what the font and text libraries that
    librsvg draws with keep for the process's life (fontconfig's, pango's,
    glib's caches), and only that (tests/plot/lsan.supp), for the tools
    this test runs."""
    supp = os.path.join(SRC, "tests", "plot", "lsan.supp")
    os.environ["LSAN_OPTIONS"] = ":".join(
        x for x in (os.environ.get("LSAN_OPTIONS"), "suppressions=" +
                    os.path.abspath(supp), "print_suppressions=0") if x)


def read_png(path):
    """A PNG file's pixels as a uint8 array (rows, columns, channels),
    decoded here with zlib (PNG 1.2: 8-bit grey, grey+alpha, RGB, RGBA or
    palette, not interlaced), so that the pixel checks need no image tool."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("%s: not a PNG file" % path)
    pos, idat, plte = 8, [], None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, inter = struct.unpack(">IIBBBBB", body)
        elif kind == b"PLTE":
            plte = np.frombuffer(body, np.uint8).reshape(-1, 3)
        elif kind == b"IDAT":
            idat.append(body)
        pos += 12 + n
    chans = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[ctype]
    if depth != 8 or inter:
        raise ValueError("%s: %d-bit or interlaced PNG" % (path, depth))
    raw = zlib.decompress(b"".join(idat))
    stride, rows, prev = w * chans, [], bytes(w * chans)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)]
        if f == 0:
            cur = line
        elif f == 2:  # Up
            cur = bytes((a + b) & 255 for a, b in zip(line, prev))
        elif f == 1:  # Sub: a running sum of each channel
            v = np.frombuffer(line, np.uint8).reshape(w, chans)
            cur = (np.cumsum(v, axis=0, dtype=np.int64) & 255).astype(np.uint8).tobytes()
        else:  # Average (3) and Paeth (4) depend on the byte to the left
            cur = bytearray(stride)
            for i in range(stride):
                a = cur[i - chans] if i >= chans else 0
                b = prev[i]
                if f == 3:
                    cur[i] = (line[i] + ((a + b) >> 1)) & 255
                    continue
                c = prev[i - chans] if i >= chans else 0
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                pred = a if pa <= pb and pa <= pc else b if pb <= pc else c
                cur[i] = (line[i] + pred) & 255
            cur = bytes(cur)
        rows.append(cur)
        prev = cur
    px = np.frombuffer(b"".join(rows), np.uint8).reshape(h, w, chans)
    return plte[px[:, :, 0]] if ctype == 3 else px
