"""Every tool: --help goes to stdout with exit 0, -V names the version,
every long option that --help lists is documented in the tool's man page,
the page has EXIT STATUS, EXAMPLES and SEE ALSO, and an unknown option is a
usage error (exit 2, a hint on stderr).  Every page renders without a
warning both under mandoc -Tlint and as Debian's man(1) renders it, with
groff's mdoc macros (the two differ: groff stopped railfit(1) at a
reference that mandoc takes)."""
import glob
import os
import re
import subprocess

from railtest import SRC, Tap, program, run

TOOLS = ["railwelch", "railpeaks", "railmatch", "railmodel", "railsynth",
         "railplot", "railstore", "railreport", "railfit"]
t = Tap()
version = None
with open(os.path.join(SRC, "meson.build")) as f:
    version = re.search(r"version : '([^']+)'", f.read()).group(1)
for name in TOOLS:
    page = os.path.join(SRC, "man", name + ".1")
    h = run([name, "--help"])
    t.ok(h.returncode == 0 and h.stdout.startswith(b"usage: " + name.encode())
         and h.stderr == b"", "%s --help: usage on stdout, exit 0" % name, h.stderr)
    v = run([name, "-V"])
    t.ok(v.returncode == 0 and version.encode() in v.stdout,
         "%s -V prints version %s" % (name, version), v.stdout)
    u = run([name, "--no-such-option"])
    t.ok(u.returncode == 2 and u.stderr.startswith(name.encode() + b": ")
         and u.stdout == b"", "%s: unknown option is a usage error" % name, u.stderr)
    if not t.ok(os.path.exists(page), "%s has a man page" % name):
        continue
    text = subprocess.run(["mandoc", "-Tascii", page], stdout=subprocess.PIPE,
                          check=True).stdout.decode()
    text = re.sub(r".\x08", "", text)
    opts = sorted(set(re.findall(r"--[a-z][a-z0-9-]*", h.stdout.decode())))
    missing = [o for o in opts if o not in text]
    t.ok(opts and not missing, "%s: all %d long options of --help are in the man page"
         % (name, len(opts)), "missing: %s" % missing)
    src = open(page).read()
    t.ok(all(".Sh " + s in src for s in ("EXIT STATUS", "EXAMPLES", "SEE ALSO")),
         "%s.1 has EXIT STATUS, EXAMPLES and SEE ALSO" % name)
PAGES = sorted(os.path.basename(p) for p in glob.glob(os.path.join(SRC, "man", "*.[1-9]")))
t.ok(len(PAGES) >= len(TOOLS) + 2, "%d man pages found" % len(PAGES))
mandoc, groff = program("mandoc"), program("groff")
for page in PAGES:
    path = os.path.join(SRC, "man", page)
    lint = subprocess.run([mandoc, "-Tlint", "-W", "warning", path],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    t.ok(lint.returncode == 0 and not lint.stdout.strip(), "%s is mandoc -Tlint clean"
         % page, lint.stdout.decode())
    # What man(1) runs: groff with the mdoc macros, all warnings (-ww),
    # output discarded (-z).  It must say nothing.
    g = subprocess.run([groff, "-mandoc", "-Tutf8", "-ww", "-z", path],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    t.ok(g.returncode == 0 and not g.stdout.strip(),
         "%s renders under groff -mandoc -ww without a warning" % page,
         g.stdout.decode(errors="replace"))
# Two quoting macros on one line (.Pq Ql a , Ql b) nest in the output,
# "('a, 'b'')", which -Tlint does not report: look at the rendered text.
for page in PAGES:
    path = os.path.join(SRC, "man", page)
    out = subprocess.run(["mandoc", "-T", "utf8", path], stdout=subprocess.PIPE,
                         check=True).stdout.decode()
    out = re.sub(r".\x08", "", out)
    bad = [ln.strip() for ln in out.splitlines()
           if re.search("\u2019\u2019|\u201d\u201d|\u2018\u2018|\u201c\u201c", ln)]
    t.ok(not bad, "%s: no nested quotes in the rendered page" % page,
         "\n".join(bad))
t.done()
