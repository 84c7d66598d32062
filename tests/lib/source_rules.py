"""Rules of librail's sources that a compiler does not check: memory is
allocated through rail_malloc, rail_calloc, rail_realloc and rail_strdup
(which fail with a message, so that out of memory is reported and exit 1
everywhere), never with a plain malloc family call beside them (lib/core/error.c
implements them; FFTW's own fftw_malloc is needed for its alignment); the
library never changes the umask; and only lib/plot/plot_guard.c, PLplot's guard,
moves descriptors or keeps state for a longjmp.  The layers of lib/
include only their own and lower layers' headers, and a layer's private
headers stay within it and its tests."""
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


files = sorted(glob.glob(os.path.join(SRC, "lib", "*", "*.c")) +
               glob.glob(os.path.join(SRC, "tools", "*.c")))
bad = []
for f in files:
    if os.path.basename(f) == "error.c":
        continue
    for i, line in enumerate(code(f).splitlines(), 1):
        if plain.search(line):
            bad.append("%s:%d: %s" % (os.path.relpath(f, SRC), i, line.strip()))
t.ok(len(files) > 20 and not bad, "no plain malloc, calloc, realloc or strdup "
     "in lib/ and tools/ (%d files) beside lib/core/error.c" % len(files),
     "\n".join(bad))
bad = ["%s: umask" % os.path.relpath(f, SRC) for f in files
       if f.startswith(os.path.join(SRC, "lib")) and umask.search(code(f))]
t.ok(not bad, "the library never calls umask", "\n".join(bad))
process = re.compile(r"(?<![A-Za-z0-9_])(dup|dup2|dup3|freopen|fork|setjmp|"
                     r"longjmp|sigsetjmp|siglongjmp|jmp_buf|sigjmp_buf|atexit|"
                     r"at_quick_exit|on_exit|signal|sigaction|plsexit|plsabort)"
                     r"\s*\(|(?<![A-Za-z0-9_])(jmp_buf|sigjmp_buf)(?![A-Za-z0-9_])"
                     r"|F_DUPFD")
lib_sources = sorted(glob.glob(os.path.join(SRC, "lib", "*", "*.[ch]")))
bad = ["%s:%d: %s" % (os.path.relpath(f, SRC), i, line.strip())
       for f in lib_sources
       for i, line in enumerate(code(f).splitlines(), 1)
       if process.search(line)]
t.ok(len(lib_sources) > 40 and not bad, "nothing in lib/ (%d files) moves "
     "descriptors, forks, jumps or installs exit or signal handlers"
     % len(lib_sources), "\n".join(bad))


def mutable(decl):
    """A declaration (up to its = or ;) of a variable that can change:
    not const, or a pointer whose last * is not const."""
    decl = decl.split("=")[0]
    if "*" in decl:
        return not re.search(r"\*\s*const\s+\w+\s*(\[[^]]*\]\s*)*$", decl.strip())
    return not re.search(r"\bconst\b", decl)


def statics(path):
    """The mutable variables of a C file outside functions, and its
    static ones inside: (line, text)."""
    s = code(path).replace("\\\n", " ")
    s = re.sub(r"^\s*#.*$", "", s, flags=re.M)
    # A header's extern "C" { ... } holds its declarations at file scope.
    s = re.sub(r'extern\s*""\s*\{', "", s)
    out, depth, top, line, where = [], 0, [], 1, []
    for k, ch in enumerate(s):
        if ch == "\n":
            line += 1
        if ch == "{":
            depth += 1
            if depth == 1:
                top.append("{}")
            continue
        if ch == "}":
            depth = max(depth - 1, 0)     # extern "C"'s, at the end
            continue
        if depth == 0:
            top.append(ch)
            where.append(line)
        elif s.startswith("static", k) and not re.match(r"\w", s[k - 1]) \
                and not re.match(r"\w", s[k + 6]):
            decl = re.match(r"static[^;={]*", s[k:]).group(0)
            if "(" not in decl and mutable(decl):
                out.append((line, decl.strip()))
    text = re.sub(r"\)\s*\{\}", ");", "".join(top))
    for piece in text.split(";"):
        d = " ".join(piece.split())
        if not d or d.startswith("typedef") or \
                re.fullmatch(r"(static\s+)?(struct|enum|union)\s+\w*\s*\{\}", d):
            continue
        if "(" in d and "=" not in d and "(*" not in d:
            continue      # a prototype
        if mutable(re.sub(r"\{\}.*", "", d) if "=" not in d.split("{}")[0] else d):
            out.append((0, d[:80]))
    return out


pictures = sorted(glob.glob(os.path.join(SRC, "lib", "plot", "*.[ch]")) +
                  glob.glob(os.path.join(SRC, "lib", "report", "*.[ch]")))
bad = ["%s: %s" % (os.path.relpath(f, SRC), d)
       for f in pictures for _, d in statics(f)]
t.ok(len(pictures) > 10 and not bad, "no mutable file-scope or static-local "
     "variable in lib/plot and lib/report (%d files)" % len(pictures),
     "\n".join(bad))

# The layers (lib/meson.build): a folder's sources include headers of its
# own folder and of the layers its meson.build lets it see, and no other
# (the build refuses an upward #include; this names the breach plainly).
layers = sorted(os.path.basename(os.path.dirname(m))
                for m in glob.glob(os.path.join(SRC, "lib", "*", "meson.build")))
home = {os.path.basename(h): os.path.basename(os.path.dirname(h))
        for h in glob.glob(os.path.join(SRC, "lib", "*", "*.h"))}
sees = {}
for layer in layers:
    mb = open(os.path.join(SRC, "lib", layer, "meson.build"), encoding="utf-8").read()
    sees[layer] = set(re.findall(r"rail_layer_inc\['(\w+)'\]", mb)) | {layer}
include = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
bad = []
for f in sorted(glob.glob(os.path.join(SRC, "lib", "*", "*.[ch]"))):
    layer = os.path.basename(os.path.dirname(f))
    for inc in include.findall(open(f, encoding="utf-8").read()):
        h = os.path.basename(inc)
        if h in home and home[h] not in sees[layer]:
            bad.append("%s includes %s of lib/%s/, which %s does not see"
                       % (os.path.relpath(f, SRC), inc, home[h], layer))
t.ok(len(layers) >= 7 and len(home) > 40 and not bad,
     "lib/'s %d layers include only their own and lower layers' headers"
     % len(layers), "\n".join(bad))

# A layer's private headers (*_private.h, *_int.h: internals shared by a
# module's files, test hooks) are included only from that folder, its tests
# (tests/LAYER/) and its benchmarks (bench/LAYER/).
private = {h: l for h, l in home.items() if re.search(r"_(private|int)\.h$", h)}
users = (glob.glob(os.path.join(SRC, "lib", "*", "*.[ch]")) +
         glob.glob(os.path.join(SRC, "tools", "*.[ch]")) +
         glob.glob(os.path.join(SRC, "tests", "**", "*.[ch]"), recursive=True) +
         glob.glob(os.path.join(SRC, "bench", "**", "*.[ch]"), recursive=True))
bad = []
for f in sorted(users):
    rel = os.path.relpath(f, SRC).split(os.sep)
    for inc in include.findall(open(f, encoding="utf-8").read()):
        h = os.path.basename(inc)
        if h in private and not (rel[0] in ("lib", "tests", "bench")
                                 and rel[1] == private[h]):
            bad.append("%s includes %s, private to lib/%s/"
                       % ("/".join(rel), inc, private[h]))
t.ok(len(private) >= 5 and not bad, "the %d private headers (%s) are included "
     "only from their own layer, its tests and benchmarks"
     % (len(private), " ".join(sorted(private))), "\n".join(bad))
# The store's lowest rooms call nothing above them: the disk commit
# (store_sync.c) and the walk of /records (store_walk.c) use only their own
# functions and store_base.c's (strings, files), so that the queue, the
# index and the readers stand on them without a call back (the index
# commit once called up into store.c and store_read.c, and the group's
# disk sync back into the queue, held off by a static flag).
sdir = os.path.join(SRC, "lib", "store")
defined = {}
for f in glob.glob(os.path.join(sdir, "*.c")):
    for name in re.findall(r"^(rail_store_\w+)\(", open(f, encoding="utf-8").read(), re.M):
        defined[name] = os.path.basename(f)
bad = []
for room in ("store_sync.c", "store_walk.c"):
    path = os.path.join(sdir, room)
    if not os.path.exists(path):
        bad.append("lib/store/%s is missing" % room)
        continue
    for name in sorted(set(re.findall(r"\b(rail_store_\w+)\s*\(", code(path)))):
        if defined.get(name, room) not in (room, "store_base.c"):
            bad.append("lib/store/%s calls %s of %s" % (room, name, defined[name]))
t.ok(len(defined) > 50 and not bad, "lib/store/store_sync.c and store_walk.c "
     "call only themselves and store_base.c", "\n".join(bad))
busy = [os.path.relpath(f, SRC) for f in glob.glob(os.path.join(sdir, "*.c"))
        if re.search(r"static int busy", code(f))]
t.ok(not busy, "no re-entry guard in the store", " ".join(busy))
t.done()
