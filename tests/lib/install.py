"""librail from outside the tree: `meson install` into a temporary
DESTDIR, then a program that includes every installed header under
include/rail/ is built with `cc $(pkg-config --cflags --libs rail)
-Wall -Wextra -Werror` and run (the shared library), and again against
librail.a with the libraries of rail.pc's Requires.private; the shared library exports only
rail_-prefixed names (nm -D), and no private header is installed.  A C++
program includes every header too and calls the model with
std::complex<double>, which has C's double complex layout."""
import glob
import os
import re
import subprocess
import tempfile

from railtest import BUILD, SRC, Tap, program

t = Tap()
MESON = os.environ.get("RAIL_MESON", "meson")
PKG = os.environ.get("RAIL_PKG_CONFIG", "pkg-config")
CC = os.environ.get("RAIL_CC", "cc")
CXX = os.environ.get("RAIL_CXX") or program("c++")
SAN = os.environ.get("RAIL_SANITIZE", "none")
san_flags = [] if SAN in ("", "none") else ["-fsanitize=" + SAN]

PROG = r'''
%(includes)s
#include <stdio.h>
#include <string.h>

int
main(void)
{
	rail_block *b = rail_block_new("psd", "site/run1");
	double row[2] = { 0.1, 3.55 };
	rail_params p;
	char num[RAIL_DTOA_SIZE];

	if (b == NULL || rail_block_set_double(b, "spacing_m", 3.55) < 0 ||
	    rail_block_add_column(b, "freq_hz", "Hz") < 0 ||
	    rail_block_add_column(b, "psd", "m2 s-4 Hz-1") < 0 ||
	    rail_block_append_row(b, row) < 0 ||
	    rail_block_write(stdout, b) < 0) {
		fprintf(stderr, "prog: %%s\n", rail_error());
		return 1;
	}
	rail_block_free(b);
	if (rail_params_default(&p) < 0) {
		fprintf(stderr, "prog: %%s\n", rail_error());
		return 1;
	}
	rail_dtoa(num, rail_critical_speed(&p));
	printf("version %%s\ncritical %%s\n", rail_version(), num);
	/* The store, whose record files need HDF5's high-level library
	 * (dimension scales): linked statically, rail.pc must say so. */
	if (rail_store_get("/nonexistent/s.h5", "r/ch1", "psd") != NULL)
		return 1;
	printf("store: %%s\n", rail_error());
	return 0;
}
'''

CXXPROG = r'''
%(includes)s
#include <complex>
#include <cstdio>

int
main()
{
	rail_params p;
	rail_complex k[4];

	if (rail_params_default(&p) < 0 || rail_poles(&p, 600.0, 0.0, k) < 0) {
		std::fprintf(stderr, "prog: %%s\n", rail_error());
		return 1;
	}
	std::complex<double> z = k[0];
	std::printf("k1 %%.17g %%.17g\n", z.real(), z.imag());
	return 0;
}
'''


def run(args, env=None):
    return subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          env=env)


with tempfile.TemporaryDirectory(prefix="rail-install.") as tmp:
    dest = os.path.join(tmp, "dest")
    p = run([MESON, "install", "-C", BUILD, "--no-rebuild", "--quiet",
             "--destdir", dest])
    t.ok(p.returncode == 0, "meson install into a DESTDIR", p.stderr.decode())
    pcs = glob.glob(os.path.join(dest, "**", "pkgconfig", "rail.pc"),
                    recursive=True)
    t.ok(len(pcs) == 1, "rail.pc installed", pcs)
    pc = open(pcs[0]).read()
    prefix = re.search(r"^prefix=(.*)$", pc, re.M).group(1)
    root = dest + prefix
    # The installed package, moved where it is: its prefix line says so.
    pcdir = os.path.join(tmp, "pkgconfig")
    os.mkdir(pcdir)
    with open(os.path.join(pcdir, "rail.pc"), "w") as f:
        f.write(re.sub(r"^prefix=.*$", "prefix=" + root, pc, flags=re.M))
    env = dict(os.environ, PKG_CONFIG_PATH=pcdir)
    env.pop("PKG_CONFIG_SYSROOT_DIR", None)

    incdir = os.path.join(root, "include", "rail")
    headers = sorted(os.path.basename(h) for h in
                     glob.glob(os.path.join(incdir, "*.h")))
    srcheaders = sorted(os.path.basename(h) for h in
                        glob.glob(os.path.join(SRC, "lib", "*", "*.h")))
    private = [h for h in srcheaders if h not in headers]
    t.ok("rail.h" in headers and "stream.h" in headers and
         not any(h.endswith("_private.h") for h in headers),
         "public headers under include/rail/ (%d), none of the private ones"
         " (%s)" % (len(headers), " ".join(private)), headers)

    prog = os.path.join(tmp, "prog.c")
    with open(prog, "w") as f:
        f.write(PROG % {"includes": "\n".join(
            "#include <rail/%s>" % h for h in headers)})
    flags = run([PKG, "--cflags", "--libs", "rail"], env=env)
    t.ok(flags.returncode == 0 and "-lrail" in flags.stdout.decode(),
         "pkg-config --cflags --libs rail: %s" % flags.stdout.decode().strip(),
         flags.stderr.decode())
    exe = os.path.join(tmp, "prog")
    p = run([CC, "-Wall", "-Wextra", "-Werror", "-o", exe, prog] +
            flags.stdout.decode().split() + san_flags, env=env)
    t.ok(p.returncode == 0, "a program including every installed header "
         "builds with -Wall -Wextra -Werror", p.stderr.decode())
    libdir = os.path.dirname(glob.glob(os.path.join(root, "**", "librail.so"),
                                       recursive=True)[0])
    renv = dict(os.environ, LD_LIBRARY_PATH=libdir,
                RAILTOOLS_DATA=os.path.join(root, "share", "railtools"))
    need = run(["readelf", "-d", exe]).stdout.decode()
    t.ok("librail.so.0" in need, "it links the shared librail.so.0")
    p = run([exe], env=renv)
    out = p.stdout.decode()
    t.ok(p.returncode == 0 and "# spacing_m: 3.55\n" in out and
         "\n0.1\t3.55\n" in out and "version 0.1.0" in out,
         "and runs: a block written, the installed parameter files read",
         out + p.stderr.decode())
    crit = re.search(r"critical (\S+)", out)
    t.ok(crit is not None and 100 < float(crit.group(1)) < 2000,
         "the model's critical speed of the default track is plausible "
         "(%s m/s)" % (crit.group(1) if crit else None))

    # librail.a with the shared libraries of its dependencies (the system's
    # static ones may be absent): rail.pc's Requires.private, its
    # Libs.private.
    req = run([PKG, "--print-requires-private", "rail"], env=env)
    pkgs = [line.split()[0] for line in req.stdout.decode().splitlines()
            if line.strip()]
    dflags = run([PKG, "--libs"] + pkgs, env=env)
    lpriv = re.search(r"^Libs.private:(.*)$", pc, re.M)
    libs = run([PKG, "--libs", "rail"], env=env).stdout.decode().split()
    libs = [a for a in libs if a != "-lrail"] + dflags.stdout.decode().split() \
        + (lpriv.group(1).split() if lpriv else [])
    t.ok(req.returncode == 0 and dflags.returncode == 0 and
         "hdf5" in " ".join(pkgs), "rail.pc requires privately: %s"
         % " ".join(pkgs), req.stderr.decode() + dflags.stderr.decode())
    sexe = os.path.join(tmp, "prog_static")
    p = run([CC, "-Wall", "-Wextra", "-Werror", "-o", sexe, prog] +
            run([PKG, "--cflags", "rail"], env=env).stdout.decode().split() +
            ["-Wl,-Bstatic", "-lrail", "-Wl,-Bdynamic"] + libs + san_flags,
            env=env)
    t.ok(p.returncode == 0, "and against librail.a (-Wl,-Bstatic -lrail)",
         p.stderr.decode())
    if p.returncode == 0:
        q = run([sexe], env=dict(renv, LD_LIBRARY_PATH=""))
        t.ok(q.returncode == 0 and q.stdout.decode() == out and
             "librail" not in run(["readelf", "-d", sexe]).stdout.decode(),
             "the static program prints the same, without librail.so",
             q.stderr.decode())

    # C++: every header behind extern "C", complex numbers as std::complex.
    cxx = os.path.join(tmp, "prog.cc")
    with open(cxx, "w") as f:
        f.write(CXXPROG % {"includes": "\n".join(
            "#include <rail/%s>" % h for h in headers)})
    xexe = os.path.join(tmp, "prog_cxx")
    p = run([CXX, "-std=c++11", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
             "-o", xexe, cxx] + flags.stdout.decode().split() + san_flags, env=env)
    t.ok(p.returncode == 0, "a C++ program including every installed header "
         "builds with -Wall -Wextra -Wpedantic -Werror", p.stderr.decode())
    if p.returncode == 0:
        q = run([xexe], env=renv)
        k1 = [float(v) for v in q.stdout.decode().split()[1:3]] \
            if q.stdout.startswith(b"k1 ") else None
        # At V = 0 the poles are +-k, +-ik' of the beam: Im k1 > 0 (SPEC 5).
        t.ok(q.returncode == 0 and k1 is not None and k1[1] > 0,
             "and runs: the model's poles through std::complex (k1 = %s)" % k1,
             q.stderr.decode())

    so = os.path.realpath(os.path.join(libdir, "librail.so"))
    # The installed library knows no path of the source tree (its data/
    # was a fallback for parameter files once).
    blob = open(so, "rb").read() + open(glob.glob(os.path.join(
        root, "**", "librail.a"), recursive=True)[0], "rb").read()
    t.ok(os.path.join(SRC, "data").encode() not in blob and
         os.path.realpath(SRC).encode() + b"/data" not in blob,
         "librail.so and librail.a do not name the source tree's data/")
    nm = run(["nm", "-D", "--defined-only", so])
    syms = [line.split()[-1] for line in nm.stdout.decode().splitlines()
            if line.strip()]
    other = [s for s in syms if not s.startswith("rail_")]
    t.ok(nm.returncode == 0 and len(syms) > 100 and not other,
         "librail.so exports %d names, all rail_ (others: %s)"
         % (len(syms), " ".join(other[:20]) or "none"), nm.stderr.decode())
    t.ok("rail_dtoa" in syms and "rail_block_write" in syms and
         "rail_store_put" in syms and "rail_forces" in syms,
         "rail_dtoa, rail_block_write, rail_store_put, rail_forces among them")
t.done()
