"""kill -9 at random moments never damages the store: every record stored
before a kill is intact, every record the writer passed on is stored, h5py
opens the file, and a record is complete or absent.  Writers add new
records (index rewrites) and replace old ones."""

import os
import random
import signal
import subprocess
import tempfile
import time

import h5py

from railtest import Tap, tool
from storegen import peaks_block, psd_block, psd_data, records, same_bits

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_crash.")
os.chdir(tmp)
rng = random.Random(7)
seed_of = {}          # record -> the seed of its psd data
known = {}            # record -> seed, verified present and intact
damaged = []
reported = 0          # records passed on by a writer before its kill
iterations = 30

for it in range(iterations):
    # Each round: replace a few old records, add new ones, add peaks.
    text = []
    names = rng.sample(sorted(seed_of), min(3, len(seed_of)))
    names += ["k%02d_%02d/ch1" % (it, i) for i in range(8)]
    for n in names:
        seed_of.setdefault(n, 1000 + len(seed_of))
        stem = n.split("/")[0]
        text.append(psd_block(n, stem + ".wav", seed_of[n], n=513))
        text.append(peaks_block(n, stem + ".wav", seed_of[n]))
    with open("in.txt", "w") as fh:
        fh.write("".join(text))
    # A block is passed on only once its record is stored (psd records
    # are stored in groups): whatever the writer printed before the kill
    # must be in the store.
    with open("out.txt", "wb") as out:
        p = subprocess.Popen([tool("railstore"), "put", "s.h5", "in.txt"],
                             stdout=out, stderr=subprocess.PIPE)
        time.sleep(rng.uniform(0.0, 0.4))
        p.send_signal(signal.SIGKILL)
        p.wait()
    with open("out.txt", "rb") as fh:
        printed = set(ln[len(b"# record: "):].decode() for ln in
                      fh.read().split(b"\n")
                      if ln.startswith(b"# record: "))
    reported += len(printed)
    try:
        with h5py.File("s.h5", "r") as f:
            present = records(f)
            unstored = sorted(printed - set(present))
            if unstored:
                damaged.append((it, "passed on, not stored: " +
                                ",".join(unstored)))
            for n in present:
                g = f["records/" + n]
                data = g["psd/psd"][()]
                ok = same_bits(data, psd_data(seed_of[n], 513)[:, 1])
                ok = ok and all(len(g["psd/" + c]) == 513 for c in
                                ("freq_hz", "psd_lo", "psd_hi"))
                if "peaks" in g:
                    ok = ok and len(g["peaks/freq_hz"]) == 4
                if not ok:
                    damaged.append((it, n))
            lost = [n for n in known if n not in present]
            if lost:
                damaged.append((it, "lost " + ",".join(lost)))
            for n in present:
                known[n] = seed_of[n]
    except FileNotFoundError:
        if known:
            damaged.append((it, "store vanished"))
    except OSError as ex:
        damaged.append((it, "h5py cannot open the store: %s" % ex))

t.ok(not damaged, "%d kills: no record damaged or lost, store always opens" %
     iterations, damaged[:5])
t.ok(len(known) > 0, "records were stored between the kills (%d)" %
     len(known))
t.ok(reported > 0, "writers passed records on before their kills (%d)" %
     reported)
p = subprocess.run([tool("railstore"), "check", "s.h5"],
                   stdout=subprocess.PIPE, stderr=subprocess.PIPE)
t.ok(p.returncode == 0, "railstore check finds no damaged record",
     p.stdout.decode() + p.stderr.decode())
# A writer after all this completes normally and cleans the dead writers'
# temporary files.
with open("in.txt", "w") as fh:
    fh.write(psd_block("final/ch1", "final.wav", 5, n=513))
p = subprocess.run([tool("railstore"), "put", "s.h5", "in.txt"],
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
t.ok(p.returncode == 0, "a writer after the kills succeeds (no stale lock)",
     p.stderr.decode())
t.ok(os.listdir("s.h5.d/.tmp") == [], "dead writers' temporary files removed")
with h5py.File("s.h5", "r") as f:
    t.ok(all(n in records(f) for n in known) and "final/ch1" in records(f),
         "every record still there")
t.done()
