"""The longest functions of lib/ and tools/: their lines from the line that
names them to their closing brace, longest first.

    python3 tests/lib/longest.py [N] [--over LINES [--allow FILE]]

Prints the N longest (default 15); with --over, exits 1 when one is longer
than LINES.  --allow names a file of functions let off, one a line,
"path:function reason" (path from the source root; '#' starts a comment):
those are not counted, but one that is no longer over LINES is (exit 1, so
that the list holds only what is still long), and a line without a reason
is an error (exit 2).  The functions are found in the code as written here (OpenBSD
style(9): the return type on a line of its own, the name at the start of the
next, the body's braces in column 1).  Exits 2 when it finds 40 source
files or fewer (a moved tree would otherwise list nothing, silently)."""
import glob
import os
import re
import sys

SRC = os.environ.get("RAIL_SRC", os.path.join(os.path.dirname(__file__), "..", ".."))


def functions(path):
    """(name, first line, length) of each function definition in path."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out = []
    i = 0
    while i < len(lines):
        m = re.match(r"^([A-Za-z_]\w*)\(", lines[i])
        if m and i > 0 and lines[i - 1] and not lines[i - 1].startswith(("#", " ", "\t")):
            j = i
            while j < len(lines) and lines[j] != "{":
                if lines[j].rstrip().endswith(";"):
                    break  # a prototype
                j += 1
            if j < len(lines) and lines[j] == "{":
                k = j
                while k < len(lines) and lines[k] != "}":
                    k += 1
                out.append((m.group(1), i + 1, k - i + 1))
                i = k
        i += 1
    return out


# Fewer source files than this and the tree has moved (lib/ in other
# folders, RAIL_SRC wrong): a list of nothing is not "no long function".
MIN_FILES = 41


def sources():
    """The C files of lib/<layer>/ and tools/; exits 2 when there are fewer
    than MIN_FILES."""
    files = sorted(glob.glob(os.path.join(SRC, "lib", "*", "*.c")) +
                   glob.glob(os.path.join(SRC, "tools", "*.c")))
    if len(files) < MIN_FILES:
        print("longest.py: %d C files under %s/lib/*/ and %s/tools/, "
              "expected more than %d: has the tree moved?" %
              (len(files), SRC, SRC, MIN_FILES - 1), file=sys.stderr)
        sys.exit(2)
    return files


def longest():
    rows = []
    for f in sources():
        for name, line, n in functions(f):
            rows.append((n, "%s:%d" % (os.path.relpath(f, SRC), line), name))
    rows.sort(reverse=True)
    return rows


def allowed(path):
    """The allow list of path: {"file:function": reason}; exits 2 on a line
    that is not "file:function reason"."""
    out = {}
    for i, line in enumerate(open(path, encoding="utf-8"), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split(None, 1)
        if len(parts) < 2 or ":" not in parts[0]:
            print("longest.py: %s:%d: expected 'file:function reason'" %
                  (path, i), file=sys.stderr)
            sys.exit(2)
        out[parts[0]] = parts[1]
    return out


def check(rows, over, allow):
    """Lines saying what breaks the limit: a function over it that allow
    does not name, and a name in allow that is not over it (any more)."""
    bad = []
    long_ones = set()
    for length, where, name in rows:
        key = "%s:%s" % (where.rsplit(":", 1)[0], name)
        if length <= over:
            continue
        long_ones.add(key)
        if key not in allow:
            bad.append("%s (%s) is %d lines, over %d" % (name, where, length,
                                                       over))
    for key in sorted(set(allow) - long_ones):
        bad.append("%s is in the allow list but not over %d lines: take it "
                   "off the list" % (key, over))
    return bad


def main(argv):
    n, over, allow = 15, None, {}
    args = list(argv)
    if "--allow" in args:
        k = args.index("--allow")
        allow = allowed(args[k + 1])
        del args[k:k + 2]
    if "--over" in args:
        k = args.index("--over")
        over = int(args[k + 1])
        del args[k:k + 2]
    if args:
        n = int(args[0])
    rows = longest()
    for length, where, name in rows[:n]:
        print("%5d  %-40s %s" % (length, where, name))
    if over is not None:
        bad = check(rows, over, allow)
        for line in bad:
            print(line)
        if bad:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
