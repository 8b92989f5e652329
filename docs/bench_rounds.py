#!/usr/bin/env python3
"""Alternating rounds of `grade bench` builds and the native OpenGL peer.

This machine's speed drifts by 30 % and more from minute to minute (other tenants), so a
figure from one run says little and two builds timed minutes apart cannot be compared.
Each round here runs every given build of `grade` once and then the native peer, one
after the other, so all of them see the same stretch of machine; the summary is the
median over the rounds of each run's median, with the range.

    python3 docs/bench_rounds.py ROUNDS OUT.json NAME=path/to/grade [NAME=path/to/grade ...]

Each build runs `grade bench --triangles 120000 --size 256 --runs 5 --format json`; the
notes' anchor peer runs `../shared/tools/native-gl native_gl_methods.py --size 256 --tris
20000 --reps 5` (120,000 triangles: six spheres of 20,000, the anchor's own light
shaders) and the like-for-like peer `docs/native_lab_peer.py SCENE --size 256 --reps 5`
(native GL drawing `grade bench`'s own scene with the lab's shaders; the first build
exports the scene). Both the builds and the like-for-like peer also draw the anchor's
own shaders translated to the lab's interface (`docs/anchor-workload/`), as NAME_anchor
and "native_lab_anchor". OUT.json gets every round's figures, "native" for the anchor.
"""

import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NATIVE = ROOT.parent / "shared" / "tools" / "native-gl"
NATIVE_PYTHON = Path(os.environ.get("NATIVE_GL_VENV", "/tmp/native-gl-venv")) / "bin" / "python"


def grade_bench(binary, plot, data, shaders):
    command = [binary, "bench", "--data", str(data), "--shaders", str(shaders),
               "--triangles", "120000", "--size", "256", "--runs", "5", "--format", "json",
               "--plot", plot]
    out = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, check=True)
    return {run["method"]: run["median_ms"] for run in json.loads(out.stdout)["runs"]}


def native_peer(command):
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
    scratch = Path(tempfile.mkdtemp())
    plot, scene = str(scratch / "bench.png"), str(scratch / "scene")
    subprocess.run([builds[0][1], "bench", "--triangles", "120000", "--export-scene", scene],
                   capture_output=True, cwd=ROOT, check=True)
    # The peers need native-gl's environment; running the anchor first makes it.
    anchor = [str(NATIVE), "native_gl_methods.py", "--size", "256", "--tris", "20000",
              "--reps", "5"]
    lab = [str(NATIVE_PYTHON), str(ROOT / "docs" / "native_lab_peer.py"), scene,
           "--size", "256", "--reps", "5"]
    # The anchor's shaders in the lab's interface: a grader data folder whose framework
    # shaders are the anchor's (grade bench reads only those from it).
    workload = ROOT / "docs" / "anchor-workload"
    anchor_data = scratch / "anchor-data"
    for folder in ["tasks", "scenes"]:
        (anchor_data / folder).mkdir(parents=True)
    shutil.copytree(workload / "framework", anchor_data / "shaders")
    lab_anchor = lab + ["--shaders", str(workload / "shaders"),
                        "--framework", str(workload / "framework")]
    figures = {}
    for _ in range(rounds):
        for name, binary in builds:
            for suffix, data, shaders in [
                ("", ROOT / "grader", ROOT / "reference_shaders"),
                ("_anchor", anchor_data, workload / "shaders"),
            ]:
                for method, ms in grade_bench(binary, plot, data, shaders).items():
                    figures.setdefault(name + suffix, {}).setdefault(method, []).append(ms)
        for peer, command in [("native", anchor), ("native_lab", lab),
                              ("native_lab_anchor", lab_anchor)]:
            for method, ms in native_peer(command).items():
                figures.setdefault(peer, {}).setdefault(method, []).append(ms)
    Path(out).write_text(json.dumps(figures, indent=1) + "\n")
    for name, methods in figures.items():
        for method, values in methods.items():
            print(f"{name:17} {method:20} median {statistics.median(values):6.1f} ms"
                  f"  ({min(values):.1f} to {max(values):.1f})")


if __name__ == "__main__":
    main()
