"""-o naming a device, a FIFO or /dev/stdout: railplot and railreport
write into it, and leave it what it was.  Their files are otherwise
written beside the target and renamed over it (atomicfile.c); a rename
over a device puts a regular file in its place, which for a tool run as
root and -o /dev/null replaced the system's /dev/null."""

import os
import stat
import tempfile
import select
import subprocess

import numpy as np

from railtest import Tap, block_text, command, run

t = Tap()
d = tempfile.mkdtemp(prefix="out_special.", dir=os.environ.get("TMPDIR"))
f = np.arange(0, 2000.1, 5.0)
psd = 1e-2 * (1 + 20 * np.exp(-((f - 620) / 15) ** 2))
meta = [("source", "run01.wav"), ("channel", "1"), ("fs_hz", "10000"),
        ("speed_mps", "16.666666666666668")]
stream = os.path.join(d, "psd.txt")
with open(stream, "w") as fh:
    fh.write(block_text("psd", "run01/ch1", ["freq_hz", "psd"],
                        ["Hz", "m2 s-4 Hz-1"], np.c_[f, psd], meta))
    fh.write(block_text("peaks", "run01/ch1",
                        ["freq_hz", "bin", "psd", "level_db", "prominence_db"],
                        ["Hz", "1", "m2 s-4 Hz-1", "dB", "dB"],
                        [(620.0, 124, psd[124], 10 * np.log10(psd[124]), 12)],
                        meta + [("band_lo_hz", "400"), ("band_hi_hz", "1000")]))
    fh.write(block_text("matches", "run01/ch1",
                        ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m"],
                        ["Hz", "Hz", "Hz", "1", "m"],
                        [(620, 618.5, 1.5, 3, 2.5)], meta))


def through_fifo(path, args):
    """Run args writing into the FIFO path; returns (status, bytes read).
    The FIFO is held open for reading first, so that nothing blocks when
    the tool renames a file over it instead (the defect)."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    proc = subprocess.Popen(command(args), stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    data = b""
    while True:
        done = proc.poll() is not None
        select.select([fd], [], [], 0.1)
        try:
            chunk = os.read(fd, 65536)
        except BlockingIOError:
            chunk = b""
        data += chunk
        if done and not chunk:
            break
    os.close(fd)
    proc.stderr.close()
    return proc.returncode, data


# A FIFO: the picture comes out of it, and it stays a FIFO.
fifo = os.path.join(d, "pipe.svg")
os.mkfifo(fifo)
rc, got = through_fifo(fifo, ["railplot", "-o", fifo, stream])
t.ok(rc == 0, "railplot -o FIFO: exit 0")
t.ok(stat.S_ISFIFO(os.stat(fifo).st_mode), "the FIFO is still a FIFO")
t.ok(b"<svg" in got[:4096], "the SVG came through the FIFO")
t.ok(not [n for n in os.listdir(d) if n.startswith(".")],
     "no temporary file left beside it")

# /dev/stdout when standard output is a pipe: the report on the pipe.
p = run(["railreport", "-o", "/dev/stdout", stream], timeout=60)
t.ok(p.returncode == 0 and b"run01/ch1" in p.stdout,
     "railreport -o /dev/stdout writes the report to standard output",
     p.stderr.decode())

# /dev/stdout when standard output is a file the shell opened: the
# report in that file, /dev/stdout still the system's link.
cap = os.path.join(d, "cap.txt")
with open(cap, "wb") as out:
    p = subprocess.run(command(["railreport", "-o", "/dev/stdout", stream]),
                       stdout=out, stderr=subprocess.PIPE, timeout=60)
t.ok(p.returncode == 0 and b"run01/ch1" in open(cap, "rb").read(),
     "railreport -o /dev/stdout > file: the report in the file",
     p.stderr.decode())
t.ok(os.path.islink("/dev/stdout"), "/dev/stdout is still a link")

# A link of the user's to a regular file: the file replaced, the link kept.
real = os.path.join(d, "real.svg")
with open(real, "w") as fh:
    fh.write("old")
link = os.path.join(d, "link.svg")
os.symlink("real.svg", link)
p = run(["railplot", "-o", link, stream], timeout=60)
t.ok(p.returncode == 0 and os.path.islink(link) and
     b"<svg" in open(real, "rb").read()[:4096],
     "railplot -o a link: the file it leads to written, the link kept",
     p.stderr.decode())

# A character device (root can make one; the device of /dev/null).
if os.geteuid() == 0:
    dev = os.path.join(d, "null.svg")
    os.mknod(dev, stat.S_IFCHR | 0o666, os.makedev(1, 3))
    p = run(["railplot", "-o", dev, stream], timeout=60)
    st = os.stat(dev)
    t.ok(p.returncode == 0 and stat.S_ISCHR(st.st_mode) and
         os.major(st.st_rdev) == 1 and os.minor(st.st_rdev) == 3,
         "railplot -o a character device: still that device",
         p.stderr.decode())
    p = run(["railreport", "-o", dev, stream], timeout=60)
    t.ok(p.returncode == 0 and stat.S_ISCHR(os.stat(dev).st_mode),
         "railreport -o a character device: still that device")
else:
    print("# not root: no character device made (the FIFO checks stand)")
t.done()
