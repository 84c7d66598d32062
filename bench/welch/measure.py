"""Run a command; print its wall time and peak resident memory (from
getrusage of the child), so that the bench needs no /usr/bin/time."""
import resource
import subprocess
import sys
import time

t0 = time.monotonic()
p = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL)
dt = time.monotonic() - t0
ru = resource.getrusage(resource.RUSAGE_CHILDREN)
# wall time, peak RSS (MiB), exit status, CPU time (user + system)
print("%.3f %.1f %d %.3f" % (dt, ru.ru_maxrss / 1024.0, p.returncode,
                             ru.ru_utime + ru.ru_stime))
