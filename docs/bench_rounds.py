#!/usr/bin/env python3
"""Alternating rounds of `grade bench` builds and the native OpenGL peer.

This machine's speed drifts by 30 % and more from minute to minute (other tenants), so a
figure from one run says little and two builds timed minutes apart cannot be compared.
Each round here runs every given build of `grade` once and then the native peer, one
after the other, so all of them see the same stretch of machine; the summary is the
median over the rounds of each run's median, with the range.

    python3 docs/bench_rounds.py ROUNDS OUT.json NAME=path/to/grade [NAME=path/to/grade ...]

Each build runs `grade bench --triangles 120000 --size 256 --runs 5 --format json`; the
peer runs `../shared/tools/native-gl native_gl_methods.py --size 256 --tris 20000
--reps 5` (120,000 triangles: six spheres of 20,000). OUT.json gets every round's figures.
"""

import json
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NATIVE = ROOT.parent / "shared" / "tools" / "native-gl"


def grade_bench(binary, plot):
    command = [binary, "bench", "--data", str(ROOT / "grader"), "--triangles", "120000",
               "--size", "256", "--runs", "5", "--format", "json", "--plot", plot]
    out = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, check=True)
    return {run["method"]: run["median_ms"] for run in json.loads(out.stdout)["runs"]}


def native_peer():
    command = [str(NATIVE), "native_gl_methods.py", "--size", "256", "--tris", "20000",
               "--reps", "5"]
    out = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, check=True)
    medians = {}
    for line in out.stdout.splitlines():
        match = re.match(r"(\w+)\s+median\s+([\d.]+) ms", line)
        if match:
            medians[match.group(1)] = float(match.group(2))
    return medians


def main():
    rounds, out = int(sys.argv[1]), sys.argv[2]
    builds = [(name, str(Path(binary).resolve()))
              for name, binary in (arg.split("=", 1) for arg in sys.argv[3:])]
    plot = str(Path(tempfile.mkdtemp()) / "bench.png")
    figures = {name: {} for name, _ in builds}
    figures["native"] = {}
    for _ in range(rounds):
        for name, binary in builds:
            for method, ms in grade_bench(binary, plot).items():
                figures[name].setdefault(method, []).append(ms)
        for method, ms in native_peer().items():
            figures["native"].setdefault(method, []).append(ms)
    Path(out).write_text(json.dumps(figures, indent=1) + "\n")
    for name, methods in figures.items():
        for method, values in methods.items():
            print(f"{name:10} {method:20} median {statistics.median(values):6.1f} ms"
                  f"  ({min(values):.1f} to {max(values):.1f})")


if __name__ == "__main__":
    main()
