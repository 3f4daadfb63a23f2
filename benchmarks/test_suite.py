"""Wall time of the default test run, the README's test command, and its slowest tests.

    python benchmarks/test_suite.py [--slowest 15] [-- PYTEST ARGS]

Runs ``pytest`` (the options of ``[tool.pytest.ini_options]`` in pyproject.toml: the
default selection, on two workers) in a subprocess from the repository root and prints
its wall time, the pass/fail line and the slowest tests (``--durations``). The time of
each test file is the sum of its tests; with ``--dist loadfile`` one worker runs a file.
"""

import argparse
import re
import subprocess
import sys
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slowest", type=int, default=15, help="slowest tests to list")
    ap.add_argument("pytest_args", nargs="*", help="extra pytest arguments (after --)")
    args = ap.parse_args()
    cmd = [sys.executable, "-m", "pytest", "-q", "--durations=0", "--durations-min=0.5",
           *args.pytest_args]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    durations = []
    for line in proc.stdout.splitlines():
        m = re.match(r"\s*([0-9.]+)s (call|setup|teardown)\s+(\S+)", line)
        if m:
            durations.append((float(m.group(1)), m.group(2), m.group(3)))
    result = [ln for ln in proc.stdout.splitlines() if re.search(r"\d+ (passed|failed)", ln)]
    print(f"pytest (default selection, pyproject options): {wall:.1f} s wall, exit "
          f"{proc.returncode}")
    print("  " + (result[-1].strip("= ") if result else "no result line"))
    per_file = defaultdict(float)
    for sec, _, test in durations:
        per_file[test.split("::")[0]] += sec
    print(f"  summed test time {sum(per_file.values()):.1f} s; per file:")
    for name, sec in sorted(per_file.items(), key=lambda kv: -kv[1]):
        print(f"    {sec:7.1f} s  {name}")
    print(f"  slowest {args.slowest}:")
    for sec, kind, test in sorted(durations, reverse=True)[:args.slowest]:
        print(f"    {sec:7.1f} s  {kind:8s} {test}")
    return proc.returncode


if __name__ == "__main__":
    sys.exit(main())
