"""railwelch --unit accepts what railwelch(1) says it accepts, and nothing
else: the symbols and prefixes are read from the page as mandoc renders
it (so that a symbol lost to mdoc, like 'Pa' taken for a macro, counts as
undocumented), the grammar the page states is applied to a list of
candidate units, and railwelch must accept (exit 0) or refuse (exit 2,
'--unit') each one the same way.  The PSD unit of a few is checked."""
import os
import re
import subprocess
import tempfile

import numpy as np
import scipy.io.wavfile

from railtest import SRC, Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-units-")
wav = os.path.join(tmp, "u.wav")
scipy.io.wavfile.write(wav, 1000, (0.1 * np.random.default_rng(2)
                                   .standard_normal(600)).astype(np.float32))

page = subprocess.run(["mandoc", "-Tutf8", os.path.join(SRC, "man",
                                                        "railwelch.1")],
                      stdout=subprocess.PIPE, check=True).stdout.decode()
page = " ".join(re.sub(".\b", "", page).split())
m = re.search(r"--unit unit\[,unit \.\.\.\] (The unit .*?) --full-scale", page)
text = m.group(1) if m else ""
sm = re.search(r"a symbol, one of ((?:\S+ )+?)\(", text)
pm = re.search(r"after a prefix, one of ((?:\S+ )+?)\(", text)
symbols = sm.group(1).split() if sm else []
prefixes = pm.group(1).split() if pm else []
t.ok(sm is not None and pm is not None,
     "railwelch(1) lists the --unit symbols and prefixes", text)
pw = re.search(r"an integer from (\S+) to (\S+) other than 0", text)
t.ok(pw is not None, "railwelch(1) states the range of powers", text)
lo, hi = ((int(pw.group(1).replace("\u2212", "-")), int(pw.group(2)))
          if pw else (0, 0))
t.ok(all(re.search("[\u2018']%s[\u2019']" % re.escape(u), text) for u in
         ("m/s^2", "m/s/s", "m*s-2", "kg", "kPa", "1")),
     "railwelch(1) gives the examples the grammar is checked with", text)


def documented(u):
    """The grammar railwelch(1) states: terms separated by blanks, '*' or
    '.', each a symbol after an optional prefix with an optional power
    (with or without '^', or a superscript 2 or 3), or '1' alone; a '/'
    divides by the next term; the whole may be in one pair of brackets or
    parentheses."""
    if len(u) >= 2 and (u[0], u[-1]) in (("[", "]"), ("(", ")")):
        u = u[1:-1]
    u = u.replace("\u00b2", "2").replace("\u00b3", "3")
    sym = "(?:%s)?(?:%s)" % ("|".join(map(re.escape, prefixes)),
                             "|".join(map(re.escape, symbols)))
    term = r"(?:(%s)(?:\^?([+-]?\d+))?|1)" % sym
    sep = r"[ *.]"
    tokens = re.fullmatch(r"%s*%s(?:(?:%s*/%s*|%s+)%s)*%s*" % (
        sep, term, sep, sep, sep, term, sep), u)
    if not u or tokens is None:
        return False
    for mt in re.finditer(term, u):
        if mt.group(2) is not None:
            e = int(mt.group(2))
            if e == 0 or not lo <= e <= hi:
                return False
    return True


candidates = list(symbols) + ["1", "m s-2", "m/s^2", "m/s/s", "m*s-2",
                              "m.s-2", "m^-2", "m^+2", "s-8", "s8", "m / s",
                              "kg", "Pa", "kPa", "MPa", "mPa", "uPa", "µm",
                              "um", "mV", "kA", "ms", "GHz", "cN", "kt",
                              "nrad", "kN/m", "N m", "1/s", "m s-2 s2",
                              # refused
                              "", "ft", "lb", "dB", "Km", "MG", "m9", "m0",
                              "s-9", "m^", "m-", "/s", "m/", "m//s", "k1",
                              "2", "(m)", "[g]", "M", "µ", "m²", "1^2",
                              "m/s²", "[m", "(m]",
                              "m^ 2", "cd", "K", "mol"]
candidates += [p + s for p in prefixes for s in symbols]
nd = 0
for u in candidates:
    p = run(["railwelch", "-q", "--nperseg", "256", "--unit", u, wav],
            timeout=60)
    err = p.stderr.decode(errors="replace")
    accepted = p.returncode == 0
    want = documented(u)
    if want:
        nd += 1
    ok = (accepted == want and (accepted or (p.returncode == 2 and
                                             "--unit" in err)))
    t.ok(ok, "--unit %r: %s as railwelch(1) says" %
         (u, "accepted" if want else "refused"), err)
t.ok(nd > 100, "most candidates are documented units (%d)" % nd)

for u, psd in (("m/s^2", "m2 s-4 Hz-1"), ("m s-2", "m2 s-4 Hz-1"),
               ("g", "m2 s-4 Hz-1"), ("kg", "kg2 Hz-1"),
               ("Pa", "Pa2 Hz-1"), ("kPa", "Pa2 Hz-1"), ("mV", "V2 Hz-1"),
               ("m/s/s", "m2 s-4 Hz-1"), ("1", "Hz-1")):
    p = run(["railwelch", "-q", "--nperseg", "256", "--unit", u, wav],
            timeout=60)
    b = parse_stream(p.stdout)
    t.ok(p.returncode == 0 and len(b) == 1 and b[0].units[1] == psd,
         "--unit %s: PSD in %s" % (u, psd),
         b[0].units if b else p.stderr)

t.done()
