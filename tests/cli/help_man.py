"""Every tool: --help goes to stdout with exit 0, -V names the version,
every long option that --help lists is documented in the tool's man page,
the page is mandoc -Tlint clean and has EXIT STATUS, EXAMPLES and SEE ALSO,
and an unknown option is a usage error (exit 2, a hint on stderr)."""
import os
import re
import subprocess

from railtest import SRC, Tap, run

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
    lint = subprocess.run(["mandoc", "-Tlint", "-W", "warning", page],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    t.ok(lint.returncode == 0 and not lint.stdout.strip(),
         "%s.1 is mandoc -Tlint clean" % name, lint.stdout.decode())
    src = open(page).read()
    t.ok(all(".Sh " + s in src for s in ("EXIT STATUS", "EXAMPLES", "SEE ALSO")),
         "%s.1 has EXIT STATUS, EXAMPLES and SEE ALSO" % name)
for page in ("rail-stream.5", "rail-store.5"):
    path = os.path.join(SRC, "man", page)
    lint = subprocess.run(["mandoc", "-Tlint", "-W", "warning", path],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    t.ok(lint.returncode == 0 and not lint.stdout.strip(), "%s is mandoc -Tlint clean"
         % page, lint.stdout.decode())
# Two quoting macros on one line (.Pq Ql a , Ql b) nest in the output,
# "('a, 'b'')", which -Tlint does not report: look at the rendered text.
for page in [n + ".1" for n in TOOLS] + ["rail-stream.5", "rail-store.5"]:
    path = os.path.join(SRC, "man", page)
    out = subprocess.run(["mandoc", "-T", "utf8", path], stdout=subprocess.PIPE,
                         check=True).stdout.decode()
    out = re.sub(r".\x08", "", out)
    bad = [ln.strip() for ln in out.splitlines()
           if re.search("\u2019\u2019|\u201d\u201d|\u2018\u2018|\u201c\u201c", ln)]
    t.ok(not bad, "%s: no nested quotes in the rendered page" % page,
         "\n".join(bad))
t.done()
