"""A pipe or a FIFO as an operand (bash's <(...), mkfifo): read as a
stream, like the standard input.  railplot and railreport look at an
operand's first bytes to tell a store from a stream; on a pipe that took
the bytes from the stream ("line 1: not a rail stream"), and railreport
opened a FIFO a second time and waited for ever for a writer."""

import os
import subprocess
import tempfile
import threading

import numpy as np

from railtest import Tap, block_text, command

t = Tap()
d = tempfile.mkdtemp(prefix="in_pipes.", dir=os.environ.get("TMPDIR"))
f = np.arange(0, 2000.1, 5.0)
psd = 1e-2 * (1 + 20 * np.exp(-((f - 620) / 15) ** 2))
meta = [("source", "run01.wav"), ("channel", "1"), ("fs_hz", "10000"),
        ("speed_mps", "16.666666666666668")]
stream = (block_text("psd", "run01/ch1", ["freq_hz", "psd"],
                     ["Hz", "m2 s-4 Hz-1"], np.c_[f, psd], meta) +
          block_text("peaks", "run01/ch1",
                     ["freq_hz", "bin", "psd", "level_db", "prominence_db"],
                     ["Hz", "1", "m2 s-4 Hz-1", "dB", "dB"],
                     [(620.0, 124, psd[124], 10 * np.log10(psd[124]), 12)],
                     meta + [("band_lo_hz", "400"), ("band_hi_hz", "1000")]) +
          block_text("matches", "run01/ch1",
                     ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m"],
                     ["Hz", "Hz", "Hz", "1", "m"],
                     [(620, 618.5, 1.5, 3, 2.5)], meta)).encode()


def feed(path_or_fd):
    if isinstance(path_or_fd, int):
        os.write(path_or_fd, stream)
        os.close(path_or_fd)
    else:
        with open(path_or_fd, "wb") as fh:
            fh.write(stream)


def through_pipe(args):
    """args with '@' replaced by /dev/fd/N of a pipe fed the stream."""
    r, w = os.pipe()
    feeder = threading.Thread(target=feed, args=(w,))
    feeder.start()
    p = subprocess.run(command([a if a != "@" else "/dev/fd/%d" % r
                                for a in args]), pass_fds=(r,),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=60)
    os.close(r)
    feeder.join(10)
    return p


def through_fifo(args, name):
    fifo = os.path.join(d, name)
    os.mkfifo(fifo)
    feeder = threading.Thread(target=feed, args=(fifo,), daemon=True)
    feeder.start()
    try:
        p = subprocess.run(command([a if a != "@" else fifo for a in args]),
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=30)
    except subprocess.TimeoutExpired:
        return None
    return p


for how, go in (("pipe", lambda a, n: through_pipe(a)),
                ("FIFO", through_fifo)):
    out = os.path.join(d, "%s.svg" % how)
    p = go(["railplot", "-o", out, "@"], "plot.fifo")
    t.ok(p is not None and p.returncode == 0 and os.path.exists(out) and
         b"<svg" in open(out, "rb").read()[:4096],
         "railplot reads a %s as its first operand" % how,
         None if p is None else p.stderr.decode())
    p = go(["railreport", "@"], "report.fifo")
    t.ok(p is not None, "railreport on a %s returns" % how)
    t.ok(p is not None and p.returncode == 0 and b"run01/ch1" in p.stdout,
         "railreport reads a %s" % how,
         None if p is None else p.stderr.decode())
t.done()
