"""Shared helpers for railtools' Python tests: where the tools are, running
them, reading the rail stream independently of the C reader, and TAP output
that meson counts."""

import os
import shlex
import subprocess
import sys
from urllib.parse import unquote_to_bytes

import numpy as np

BUILD = os.environ.get("RAIL_BUILD", "build")
SRC = os.environ.get("RAIL_SRC", ".")


def tool(name):
    """Path of a built tool (tools/NAME in the build tree)."""
    return os.path.join(BUILD, "tools", name)


def command(args):
    """args with a tool name resolved to the build tree and, for a built
    tool, prefixed by $RAIL_TOOL_WRAPPER (e.g. valgrind; tests/run)."""
    args = list(args)
    if not os.path.sep in str(args[0]) and os.path.exists(tool(args[0])):
        args[0] = tool(args[0])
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
        if cond:
            print("ok %d - %s" % (self.n, desc))
        else:
            self.failed += 1
            print("not ok %d - %s" % (self.n, desc))
            if detail is not None:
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


def plot_suppressions():
    """Under LeakSanitizer, suppress what PLplot's fonts and drivers leak
    inside fontconfig and libltdl, and only that (tests/plot/lsan.supp),
    for the tools this test runs."""
    supp = os.path.join(SRC, "tests", "plot", "lsan.supp")
    os.environ["LSAN_OPTIONS"] = ":".join(
        x for x in (os.environ.get("LSAN_OPTIONS"), "suppressions=" +
                    os.path.abspath(supp), "print_suppressions=0") if x)
