"""Rules of librail's sources that a compiler does not check: memory is
allocated through rail_malloc, rail_calloc, rail_realloc and rail_strdup
(which fail with a message, so that out of memory is reported and exit 1
everywhere), never with a plain malloc family call beside them (lib/error.c
implements them; FFTW's own fftw_malloc is needed for its alignment); the
library never changes the umask; and only lib/plot_guard.c, PLplot's guard,
moves descriptors or keeps state for a longjmp."""
import glob
import os
import re

from railtest import SRC, Tap

t = Tap()
plain = re.compile(r"(?<![A-Za-z0-9_])(malloc|calloc|realloc|strdup)\s*\(")
umask = re.compile(r"(?<![A-Za-z0-9_])umask\s*\(")


def code(path):
    """The text without comments and string literals."""
    s = open(path, encoding="utf-8").read()
    s = re.sub(r"/\*.*?\*/", " ", s, flags=re.S)
    s = re.sub(r'"(\\.|[^"\\])*"', '""', s)
    return s


files = sorted(glob.glob(os.path.join(SRC, "lib", "*.c")) +
               glob.glob(os.path.join(SRC, "tools", "*.c")))
bad = []
for f in files:
    if os.path.basename(f) == "error.c":
        continue
    for i, line in enumerate(code(f).splitlines(), 1):
        if plain.search(line):
            bad.append("%s:%d: %s" % (os.path.relpath(f, SRC), i, line.strip()))
t.ok(len(files) > 20 and not bad, "no plain malloc, calloc, realloc or strdup "
     "in lib/ and tools/ (%d files) beside lib/error.c" % len(files),
     "\n".join(bad))
bad = ["%s: umask" % os.path.relpath(f, SRC) for f in files
       if f.startswith(os.path.join(SRC, "lib")) and umask.search(code(f))]
t.ok(not bad, "the library never calls umask", "\n".join(bad))
process = re.compile(r"(?<![A-Za-z0-9_])(dup|dup2|dup3|freopen|fork|setjmp|"
                     r"longjmp|sigsetjmp|siglongjmp|jmp_buf|plsexit|plsabort)"
                     r"(?![A-Za-z0-9_])|F_DUPFD")
bad = ["%s:%d: %s" % (os.path.relpath(f, SRC), i, line.strip())
       for f in files if f.startswith(os.path.join(SRC, "lib")) and
       os.path.basename(f) != "plot_guard.c"
       for i, line in enumerate(code(f).splitlines(), 1)
       if process.search(line)]
t.ok(not bad, "only lib/plot_guard.c moves descriptors, forks or keeps "
     "a jmp_buf (PLplot's guard)", "\n".join(bad))
t.done()
