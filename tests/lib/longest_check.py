"""No function of lib/ or tools/ is longer than 150 lines but those that
tests/lib/longest.allow lets off, each with its reason, and none there that
is no longer that long (issue 24).  longest.py, which measures them, is
checked first on a tree written here: functions of known length, a
prototype, a tree too small to be the source."""
import os
import subprocess
import sys
import tempfile

from railtest import SRC, Tap

t = Tap()
script = os.path.join(SRC, "tests", "lib", "longest.py")
LIMIT = 150


def longest(src, *args):
    env = dict(os.environ, RAIL_SRC=src)
    r = subprocess.run([sys.executable, script] + list(args), env=env,
                       capture_output=True, text=True, timeout=120)
    return r.returncode, r.stdout + r.stderr


def function(name, lines):
    """C text of a function of exactly `lines` lines from its name's line
    to its closing brace, style(9): the type on the line before."""
    body = ["\tx++;"] * (lines - 3)
    return "static int\n%s(int x)\n{\n%s\n}\n" % (name, "\n".join(body)) \
        if lines > 3 else "static int\n%s(int x)\n{\n}\n" % name


def tree(d, extra):
    """41 small C files under d/lib/core and d/tools, and extra
    {relpath: text}."""
    for i in range(30):
        p = os.path.join(d, "lib", "core", "f%02d.c" % i)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        open(p, "w").write("int f%d(void);\n\nint\nf%d(void)\n{\n\treturn 0;\n}\n"
                           % (i, i))
    for i in range(11):
        p = os.path.join(d, "tools", "t%02d.c" % i)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        open(p, "w").write(function("t%d" % i, 5))
    for rel, text in extra.items():
        p = os.path.join(d, rel)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        open(p, "w").write(text)


with tempfile.TemporaryDirectory(prefix="longest-") as d:
    tree(d, {"lib/signal/big.c": "/* a prototype is no function */\n"
             "static int big(int x);\n\n" + function("big", LIMIT + 1) +
             "\n" + function("edge", LIMIT) + "\n" + function("small", 3)})
    rc, out = longest(d, "3")
    t.ok(rc == 0 and out.split("\n")[0].split() ==
         [str(LIMIT + 1), "lib/signal/big.c:5", "big"] and
         out.split("\n")[1].split() ==
         [str(LIMIT), "lib/signal/big.c:%d" % (5 + LIMIT + 3), "edge"] and
         "small" not in out.split("\n")[2], "longest.py measures a function "
         "from its name's line to its closing brace, a prototype not counted",
         out)
    rc, out = longest(d, "--over", str(LIMIT))
    t.ok(rc == 1 and "big (lib/signal/big.c:5) is %d lines" % (LIMIT + 1)
         in out and "edge (" not in out,
         "a function of %d lines fails the check, one of %d passes" %
         (LIMIT + 1, LIMIT), out)
    allow = os.path.join(d, "allow")
    open(allow, "w").write("# comment\n\nlib/signal/big.c:big  being "
                           "shortened elsewhere\n")
    rc, out = longest(d, "--over", str(LIMIT), "--allow", allow)
    t.ok(rc == 0, "an allow-list entry with its reason lets it off", out)
    open(allow, "w").write("lib/signal/big.c:big\n")
    rc, out = longest(d, "--over", str(LIMIT), "--allow", allow)
    t.ok(rc == 2 and "expected 'file:function reason'" in out,
         "an allow-list entry without a reason is refused", out)
    open(allow, "w").write("lib/signal/big.c:big  long\n"
                           "lib/signal/big.c:edge  no longer long\n")
    rc, out = longest(d, "--over", str(LIMIT), "--allow", allow)
    t.ok(rc == 1 and "lib/signal/big.c:edge is in the allow list but not "
         "over" in out, "an allow-list entry that is not over the limit "
         "fails the check (the list holds only what is still long)", out)
    os.remove(os.path.join(d, "tools", "t00.c"))
    os.remove(os.path.join(d, "tools", "t01.c"))
    rc, out = longest(d, "--over", str(LIMIT))
    t.ok(rc == 2 and "has the tree moved?" in out,
         "40 source files or fewer: exit 2, not an empty list", out)

rc, out = longest(SRC, "--over", str(LIMIT), "--allow",
                  os.path.join(SRC, "tests", "lib", "longest.allow"))
t.ok(rc == 0, "no function of lib/ or tools/ over %d lines but those "
     "tests/lib/longest.allow lets off, and each of those still is" % LIMIT,
     out)
t.done()
