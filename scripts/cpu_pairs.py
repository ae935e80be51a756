"""Median CPU-time ratio of two commands run in turn (BENCHMARKS.md, *Against the reference's C port*).

Usage: python3 scripts/cpu_pairs.py PAIRS 'COMMAND A' 'COMMAND B' [DIRECTORY OF A]

Each pair runs A, then B, both with output to /dev/null, and reads each process's user + system
time from its rusage (os.wait4). Three pairs warm up first. Prints the median time of each and
the median of the ratios A / B. A command that fails stops the script with its exit status.
"""

import os
import shlex
import statistics
import subprocess
import sys


def cpu_seconds(command, cwd=None):
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=cwd)
    _, status, usage = os.wait4(process.pid, 0)
    if status != 0:
        sys.exit(f"{shlex.join(command)} exited with status {os.waitstatus_to_exitcode(status)}")
    return usage.ru_utime + usage.ru_stime


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    pairs = int(sys.argv[1])
    a, b = shlex.split(sys.argv[2]), shlex.split(sys.argv[3])
    cwd_a = sys.argv[4] if len(sys.argv) == 5 else None
    for _ in range(3):
        cpu_seconds(a, cwd_a)
        cpu_seconds(b)
    times_a, times_b = [], []
    for _ in range(pairs):
        times_a.append(cpu_seconds(a, cwd_a))
        times_b.append(cpu_seconds(b))
    ratio = statistics.median(x / y for x, y in zip(times_a, times_b))
    print(
        f"A {statistics.median(times_a) * 1e3:.2f} ms, B {statistics.median(times_b) * 1e3:.2f} ms, "
        f"A / B {ratio:.2f}x (median of {pairs} pairs)"
    )


if __name__ == "__main__":
    main()
