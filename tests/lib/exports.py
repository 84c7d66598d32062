"""What librail.so exports is exactly what its installed headers declare:
the functions the compiler reads in rail_public_headers (gcc -aux-info on
one file that includes them all) against the dynamic symbols the shared
library defines (nm -D).  The rail_ functions of internal headers, which
the tools and tests reach through the static library, stay inside.

usage: exports.py LIBRAIL.so LIBRAIL.a HEADER..."""
import os
import re
import subprocess
import sys
import tempfile

from railtest import Tap

t = Tap()
CC = os.environ.get("RAIL_CC", "cc")
so, ar, headers = sys.argv[1], sys.argv[2], [os.path.realpath(h) for h in sys.argv[3:]]


def nm(args):
    p = subprocess.run(["nm"] + args, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE)
    syms = {}
    for line in p.stdout.decode().splitlines():
        f = line.split()
        if len(f) >= 2 and f[-2] not in ("U", "w", "v"):
            syms[f[-1]] = f[-2]
    return p.returncode, syms, p.stderr.decode()


with tempfile.TemporaryDirectory(prefix="rail-exports.") as tmp:
    src = os.path.join(tmp, "all.c")
    aux = os.path.join(tmp, "all.aux")
    with open(src, "w") as f:
        for h in headers:
            f.write('#include "%s"\n' % h)
    incs = sorted({"-I" + os.path.dirname(h) for h in headers})
    p = subprocess.run([CC, "-std=c11", "-D_POSIX_C_SOURCE=200809L",
                        "-D_DEFAULT_SOURCE", "-fsyntax-only", "-aux-info",
                        aux] + incs + [src],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if p.returncode != 0 or not os.path.exists(aux):
        print("1..0 # SKIP %s cannot list declarations (-aux-info): %s"
              % (CC, p.stderr.decode()[:200]))
        sys.exit(0)
    declared = set()
    for line in open(aux, encoding="utf-8"):
        m = re.match(r"/\* (.*):\d+:N[CF] \*/ extern .*?(\w+) \(", line)
        if m and os.path.realpath(m.group(1)) in headers:
            declared.add(m.group(2))

rc, exported, err = nm(["-D", "--defined-only", so])
rc2, static, err2 = nm(["--defined-only", ar])
internal = {n for n, k in static.items() if n.startswith("rail_") and
            k in "TDBR" and n not in declared}
t.ok(len(declared) > 150 and all(n.startswith("rail_") for n in declared),
     "%d functions declared in the %d installed headers, all rail_"
     % (len(declared), len(headers)),
     " ".join(sorted(n for n in declared if not n.startswith("rail_"))))
t.ok(rc == 0 and set(exported) == declared,
     "librail.so exports exactly those (%d symbols)" % len(exported),
     err + "exported, not declared: %s\ndeclared, not exported: %s" % (
         " ".join(sorted(set(exported) - declared)) or "none",
         " ".join(sorted(declared - set(exported))) or "none"))
t.ok(all(k in "TW" for k in exported.values()),
     "only functions, no data", " ".join(n for n, k in exported.items()
                                         if k not in "TW"))
t.ok(rc2 == 0 and len(internal) > 50 and not internal & set(exported),
     "the %d rail_ names of internal headers (e.g. %s) are defined in "
     "librail.a, not exported" % (len(internal), ", ".join(
         n for n in ("rail_fig_layout", "rail_chanstat_get",
                     "rail_sndio_virtual") if n in internal)),
     err2 + " ".join(sorted(internal & set(exported))))
# A program linked with librail.a meets every global name of it: none but
# rail_ ones, so that its own store_mkdir_p or svg_text cannot clash.
# (Names from the compiler, a sanitizer's among them, begin with _.)
foreign = sorted(n for n, k in static.items() if k in "TDBRC" and
                 not n.startswith(("rail_", "_")))
t.ok(rc2 == 0 and not foreign, "every global name of librail.a is rail_ "
     "(%d names)" % len([n for n, k in static.items() if k in "TDBRC"]),
     " ".join(foreign[:20]))
t.done()
