"""The programs the suites call from outside the build tree are the ones
railtest.PROGRAMS names, each from a Debian package that .ci/packages
installs (or that every Debian system has, priority required), and each is
there.  CI runs on the machine a change was made on, where a program
installed by hand hides a missing install step; on a fresh machine the same
tests then fail (ImageMagick's convert, issue 21).  So the calls are found
in the sources themselves: the first word of a command list in the Python
tests and benchmarks, the words in command position in the shell scripts,
find_program() in meson.build."""
import glob
import os
import re
import subprocess

from railtest import PROGRAMS, SRC, SYSTEM_PATH, Tap

t = Tap()
# What every Debian system has (packages of priority required), the shell's
# own words, and what the project builds itself.
REQUIRED = set("""bash basename cat chmod cmp cp cut date df diff dirname du
echo env expr false find grep gzip head id kill ln ls mkdir mktemp mv nproc
printf readlink realpath rm rmdir sed seq sleep sort stat tail tar tee test
timeout touch tr true uniq wc xargs yes""".split())
SHELL = set("""case cd command do done elif else esac exec exit export fi for
function if in local mapfile pwd read return set shift then trap unset until
wait while""".split())
OURS = {os.path.basename(f)[:-2] for f in glob.glob(os.path.join(SRC, "tools", "rail*.c"))}
OURS |= {"python3"}  # python3 itself: meson finds it, and every test needs it


def strip_comments(text, mark="#"):
    return "\n".join(re.sub(r"(^|\s)%s.*" % mark, "", ln) for ln in text.splitlines())


def shell_code(text):
    """The text with the literal parts of quoted strings and ${...}
    expansions blanked to a % and spaces (newlines kept), so that words in
    an echo or a variable's value are not taken for commands, nor the words
    after a quoted command ("$work/x" gen); $(...) stays."""
    out, i, n, quote = [], 0, len(text), None
    while i < n:
        c = text[i]
        if quote is None and c == "\\" and i + 1 < n:
            out.append("  ")
            i += 2
            continue
        if quote == "'":
            if c == "'":
                quote = None
            out.append("\n" if c == "\n" else " ")
        elif c == "$" and text.startswith("${", i):
            depth, j = 0, i
            while j < n:
                depth += {"{": 1, "}": -1}.get(text[j], 0)
                if depth == 0 and text[j] == "}":
                    break
                j += 1
            out.append("%" + re.sub(r"[^\n]", " ", text[i + 1:j + 1]))
            i = j + 1
            continue
        elif c == "$" and text.startswith("$((", i):  # arithmetic
            depth, j = 0, i + 1
            while j < n:
                depth += {"(": 1, ")": -1}.get(text[j], 0)
                if depth == 0:
                    break
                j += 1
            out.append("%" + re.sub(r"[^\n]", " ", text[i + 1:j + 1]))
            i = j + 1
            continue
        elif c == "$" and text.startswith("$(", i):
            out.append("$(")
            i += 2
            continue
        elif quote == '"':
            if c == '"':
                quote = None
            out.append(c if c in "\n)" else " ")
        elif c in "'\"":
            quote = c
            out.append("%")
        else:
            out.append(c)
        i += 1
    return "".join(out)


calls = {}  # program -> first place it is called


def saw(name, where):
    calls.setdefault(name, where)


# Python: run(["prog", ...]), subprocess.*(["prog", ...]), program("prog"),
# shutil.which("prog").
py_call = re.compile(r"""(?:\brun|subprocess\.\w+|\bPopen|\bprogram|\bwhich)\(\s*\[?\s*["']([A-Za-z][\w.+-]*)["']""")
py_files = sorted(glob.glob(os.path.join(SRC, "tests", "**", "*.py"), recursive=True) +
                  glob.glob(os.path.join(SRC, "bench", "**", "*.py"), recursive=True))
for f in py_files:
    if os.path.basename(f) in ("programs.py", "railtest.py"):
        continue  # their own texts name the calls they look for
    text = open(f, encoding="utf-8").read()
    for m in py_call.finditer(text):
        saw(m.group(1), "%s:%d" % (os.path.relpath(f, SRC), text.count("\n", 0, m.start()) + 1))

# Shell: a word at the start of a command (line start, after | ; && || $( `
# or a keyword that starts a command), and the programs of a quoted wrapper
# such as RAIL_TOOL_WRAPPER="valgrind ...".
sh_files = [os.path.join(SRC, p) for p in ("tests/run", "tests/fuzz/run", ".ci/run",
                                            ".ci/demo", ".ci/install-deps")]
sh_files += sorted(glob.glob(os.path.join(SRC, "bench", "*", "*.sh")))
sh_files += sorted(glob.glob(os.path.join(SRC, "data", "**", "*.sh"), recursive=True))
start = re.compile(r"""(?:^|[|;&(`]|\$\(|\b(?:then|do|else|exec|time|!|if|while|until)\s)\s*"""
                   r"""((?:[A-Z_][A-Z0-9_]*=\S*\s+|\$\w+\s+)*)([A-Za-z][\w.+-]*)(?=\s|$|;|\))""", re.M)
quoted = re.compile(r"""=["']([a-z][\w.+-]*)\s""")
for f in sh_files:
    if not os.path.exists(f):
        continue
    text = open(f, encoding="utf-8").read()
    # Here-documents are data for another program, not commands.
    text = re.sub(r"""<<-?\s*['"]?(\w+)['"]?[^\n]*\n.*?\n\s*\1\n""",
                  lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    wrappers = [m.group(1) for m in quoted.finditer(text) if m.group(1) in PROGRAMS]
    text = shell_code(strip_comments(text))
    funcs = set(re.findall(r"^\s*(\w+)\s*\(\)", text, re.M))
    for m in start.finditer(text):
        word = m.group(2)
        if word in SHELL or word in funcs or re.match(r"^\s*%s=" % re.escape(word), text[m.start(2):]):
            continue
        saw(word, "%s:%d" % (os.path.relpath(f, SRC), text.count("\n", 0, m.start(2)) + 1))
    for w in wrappers:
        saw(w, os.path.relpath(f, SRC))
    # CC=clang meson setup ...: a compiler named for a build.
    for m in re.finditer(r"\bCC=([a-z][\w.+-]*)", text):
        saw(m.group(1), os.path.relpath(f, SRC))

# meson: find_program('x', 'y') — the first name is the one asked for.
for f in sorted(glob.glob(os.path.join(SRC, "**", "meson.build"), recursive=True)):
    text = strip_comments(open(f, encoding="utf-8").read())
    for m in re.finditer(r"find_program\(\s*'([^']+)'", text):
        saw(m.group(1), os.path.relpath(f, SRC))

t.ok(len(py_files) > 50 and len(sh_files) > 8 and len(calls) > 15,
     "the scan found the suites' calls (%d Python files, %d scripts, %d programs)"
     % (len(py_files), len(sh_files), len(calls)))
unknown = ["%s (%s)" % (p, w) for p, w in sorted(calls.items())
           if p not in PROGRAMS and p not in REQUIRED and p not in OURS]
t.ok(not unknown, "every outside program the suites call is in railtest.PROGRAMS",
     "add each with its Debian package: " + ", ".join(unknown))
unused = sorted(set(PROGRAMS) - set(calls))
t.ok(not unused, "every program in railtest.PROGRAMS is called somewhere",
     ", ".join(unused))

listed = set()
for ln in open(os.path.join(SRC, ".ci", "packages"), encoding="utf-8"):
    ln = ln.split("#")[0].strip()
    if ln:
        listed.add(ln)


def priority(pkg):
    p = subprocess.run(["/usr/bin/dpkg-query", "-W", "-f=${Priority}", pkg],
                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    return p.stdout.decode() if p.returncode == 0 else None


for prog in sorted(set(PROGRAMS) & set(calls)):
    pkg = PROGRAMS[prog]
    ok = pkg in listed or priority(pkg) == "required"
    t.ok(ok, "%s (called at %s): Debian package %s is in .ci/packages"
         % (prog, calls[prog], pkg), "add %s to .ci/packages" % pkg)
    found = None
    for d in SYSTEM_PATH.split(":"):
        if os.access(os.path.join(d, prog), os.X_OK):
            found = os.path.join(d, prog)
            break
    if not t.ok(found is not None, "%s is installed" % prog,
                "program %s not found: install Debian package %s" % (prog, pkg)):
        continue
    # Owned by a Debian package (cc is gcc-12's through the alternatives,
    # so the owner need not be the package named above, which depends on it).
    owner = ""
    real = os.path.realpath(found)
    for path in (real, re.sub(r"^/usr/", "/", real)):  # merged /usr
        owner = owner or subprocess.run(["/usr/bin/dpkg", "-S", path],
                                        stdout=subprocess.PIPE,
                                        stderr=subprocess.DEVNULL).stdout.decode()
    t.ok(owner != "", "%s comes from a Debian package (%s)"
         % (prog, owner.split(":")[0] or "none"),
         "%s is no installed package's file: installed by hand?" % found)
t.done()
