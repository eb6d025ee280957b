"""A small process that starts the measured children for the harness.

The harness grows as it works; a child forked from it would inherit its peak resident
set in ru_maxrss (Linux carries the high-water mark across fork and exec). This helper is
started first, while the harness is small, and stays a bare interpreter: children started
from it report their own peak memory. Protocol: one JSON request per line on stdin
({"cmd", "cwd", "timeout", "stdout", "stderr"}), one JSON reply per line on stdout
({"wall", "cpu", "rc", "maxrss_kib", "timed_out"}).
"""
import json
import os
import subprocess
import sys
import threading
import time


def main() -> None:
    for line in sys.stdin:
        req = json.loads(line)
        with open(req["stdout"], "wb") as out, open(req["stderr"], "wb") as err:
            t0 = time.perf_counter()
            p = subprocess.Popen(req["cmd"], stdout=out, stderr=err, stdin=subprocess.DEVNULL, cwd=req.get("cwd"))
            killed = threading.Event()

            def _kill(p=p, killed=killed):
                killed.set()
                try:
                    p.kill()
                except OSError:
                    pass

            timer = threading.Timer(float(req["timeout"]), _kill)
            timer.start()
            try:
                _, status, ru = os.wait4(p.pid, 0)
            finally:
                timer.cancel()
            wall = time.perf_counter() - t0
            p.returncode = os.waitstatus_to_exitcode(status)
        sys.stdout.write(json.dumps({"wall": wall, "cpu": ru.ru_utime + ru.ru_stime, "rc": p.returncode,
                                     "maxrss_kib": ru.ru_maxrss, "timed_out": killed.is_set()}) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
