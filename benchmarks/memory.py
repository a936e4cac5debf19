"""Benchmark: peak memory of `gaitsim walk` against the simulated duration.

Results stream to disk chunk by chunk (results/folder.py), so memory should not grow with the
duration.  Each walk runs in a fresh process that reports its own peak resident set size; the
10 s walk is the baseline the long one is compared with.  Target (issue 11): a 600 s walk under
500 MB.

    python benchmarks/memory.py [--duration 600]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time

CHILD = """
import resource, sys
from gaitsim.cli import main
status = main(sys.argv[1:])
print("peak_kb", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, "status", status)
"""


def walk(duration: float, folder: str) -> tuple[float, float, str]:
    """Peak RSS [MB], wall time [s] and the last line of a walk in its own process."""
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", CHILD, "walk", "--quiet", "--duration",
                           str(duration), "--out", f"{folder}/walk_{duration:g}"],
                          capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    line = [s for s in done.stdout.splitlines() if s.startswith("peak_kb")][-1].split()
    walked = [s for s in done.stdout.splitlines() if s.startswith("walk:")][-1]
    return int(line[1]) / 1024, wall, walked


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=600.0)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        runs = {d: walk(d, folder) for d in (10.0, args.duration)}
    for duration, (peak, wall, walked) in runs.items():
        print(f"{duration:g} s walk: peak {peak:.0f} MB, {wall:.1f} s wall ({walked})")
    (base, _, _), (long, _, _) = runs[10.0], runs[args.duration]
    print(f"peak memory {args.duration:g} s / 10 s: {long / base:.2f}; "
          f"{'under' if long < 500 else 'OVER'} the 500 MB target")


if __name__ == "__main__":
    main()
