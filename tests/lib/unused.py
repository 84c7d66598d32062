"""No dead functions behind librail's private headers: every function
that a header of lib/ which is not installed declares (the public ones,
rail_public_headers, are API for programs outside the tree) is called or
taken somewhere in lib/, tools/ or tests/ besides its own definition (a
hook that only a test calls counts as used).  A helper that nothing calls
any more (rail_plot_text_w and rail_report_same_track were) is a second
way of doing a thing, kept by nobody.  The calls are found in the sources
(comments and strings removed), by the function's name and the short name
a header's #define gives it."""
import glob
import os
import re

from railtest import SRC, Tap

t = Tap()


def code(path):
    s = open(path, encoding="utf-8").read()
    s = re.sub(r"/\*.*?\*/", " ", s, flags=re.S)
    s = re.sub(r"//[^\n]*", " ", s)
    # Character literals first: a '"' would open a string.
    s = re.sub(r"'(\\.|[^'\\\n])'", "' '", s)
    return re.sub(r'"(\\.|[^"\\\n])*"', '""', s)


meson = open(os.path.join(SRC, "lib", "meson.build"), encoding="utf-8").read()
pub = re.search(r"rail_public_headers\s*=\s*files\(([^)]*)\)", meson)
public = {os.path.join(SRC, "lib", p) for p in re.findall(r"'([^']+)'",
                                                          pub.group(1))}
t.ok(len(public) >= 10, "the public headers are read from lib/meson.build "
     "(%d)" % len(public))
headers = sorted(h for h in glob.glob(os.path.join(SRC, "lib", "*", "*.h"))
                 if h not in public)
sources = sorted(glob.glob(os.path.join(SRC, "lib", "*", "*.[ch]")) +
                 glob.glob(os.path.join(SRC, "tools", "*.[ch]")) +
                 glob.glob(os.path.join(SRC, "tests", "**", "*.c"),
                           recursive=True))
text = {f: code(f) for f in sources}
alias = {}
for h in headers:
    for m in re.finditer(r"^#define\s+(\w+)\s+(rail_\w+)\s*$", text[h], re.M):
        alias.setdefault(m.group(2), set()).add(m.group(1))
        alias.setdefault(m.group(1), set()).add(m.group(2))
# A prototype: a line from column 0 that is not a preprocessor line, up to
# the name before "(" (the type may be on the line before, as in STYLE.md).
proto = re.compile(r"^(?!#|static|typedef|struct\s+\w+\s*\{)[A-Za-z_][\w \t\*]*?"
                   r"\b([A-Za-z_]\w*)\s*\(", re.M)
declared = set()
for h in headers:
    for m in proto.finditer(text[h]):
        if m.group(1) not in ("if", "while", "for", "return", "sizeof"):
            declared.add(m.group(1))
t.ok(len(declared) > 100, "the private headers' functions are found (%d)"
     % len(declared))
dead = []
for name in sorted(declared):
    names = {name} | alias.get(name, set())
    pat = re.compile(r"(?<![\w.>])(%s)\b" % "|".join(map(re.escape, names)))
    uses = 0
    for f in sources:
        if f.endswith(".h"):
            continue
        for m in pat.finditer(text[f]):
            # Its definition: the name at the start of a line, "(" after.
            line_start = text[f].rfind("\n", 0, m.start()) + 1
            if line_start == m.start() and text[f][m.end():m.end() + 1] == "(":
                continue
            uses += 1
    if uses == 0:
        dead.append(name)
t.ok(not dead, "every function of a private header is used in lib/, "
     "tools/ or tests/", "never called: %s" % ", ".join(dead))
t.done()
