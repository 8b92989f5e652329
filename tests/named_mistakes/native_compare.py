"""Usage, from the repository root: ~/.cache/native-gl-venv/bin/python tests/named_mistakes/native_compare.py [TASK...]
Render each tests/named_mistakes case and its same_as fidelity bug case natively (Mesa llvmpipe, EGL,
real geometry shaders) with tests/fidelity/native_check.py's scenes and renders; report the exact
difference between the two image sets and the grader-criteria comparison (without FLIP), and also
whether each differs from the reference."""
import importlib.util, pathlib, sys, tomllib
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("nc", ROOT / "tests/fidelity/native_check.py")
nc = importlib.util.module_from_spec(spec); spec.loader.exec_module(nc)

# Byte-for-byte sources (CRLF, UTF-8, no final newline reach Mesa unchanged).
def program(files):
    key = tuple(sorted((k, str(v)) for k, v in files.items()))
    if key not in nc._programs:
        kw = {{"vertex": "vertex_shader", "geometry": "geometry_shader", "fragment": "fragment_shader"}[s]:
              pathlib.Path(p).read_bytes().decode("utf-8") for s, p in files.items()}
        nc._programs[key] = nc.ctx.program(**kw)
    return nc._programs[key]
nc.program = program

cases = tomllib.loads((ROOT / "tests/named_mistakes/cases.toml").read_text())["case"]
only = sys.argv[1:]
bad = 0
for c in cases:
    if only and c["task"] not in only:
        continue
    task = tomllib.loads((ROOT / "grader/tasks" / f"{c['task']}.toml").read_text())
    th = task["thresholds"]
    mine_dir = ROOT / "tests/named_mistakes" / c["task"] / c["name"]
    if not c["same_as"]:
        # A control: its pictures must match no seeded bug with a hint.
        mine = nc.render(task, mine_dir)
        fidelity = tomllib.loads((ROOT / "tests/fidelity" / c["task"] / "cases.toml").read_text())["case"]
        like = [b["name"] for b in fidelity if b.get("hint")
                and all(nc.compare(a, o, th)[0] for (_, a), (_, o)
                        in zip(mine, nc.render(task, ROOT / "tests/fidelity" / c["task"] / b["name"])))]
        bad += bool(like)
        print(f"{'BAD' if like else 'ok '} {c['task']}/{c['name']}: like no seeded bug: {not like} {like}", flush=True)
        continue
    bug_dir = ROOT / "tests/fidelity" / c["task"] / c["same_as"]
    # which files each folder changes
    mine_files = sorted(p.name for p in mine_dir.iterdir())
    bug_files = sorted(p.name for p in bug_dir.iterdir())
    try:
        mine = nc.render(task, mine_dir)
        bug = nc.render(task, bug_dir)
        ref = dict(nc.render(task, ROOT / "reference_shaders"))
    except Exception as exc:
        print(f"ERR {c['task']}/{c['name']}: {str(exc).splitlines()[0][:200]}"); bad += 1; continue
    assert [n for n, _ in mine] == [n for n, _ in bug]
    maxdiff, ndiff, total, crit_fail = 0.0, 0, 0, []
    for (n, a), (_, b) in zip(mine, bug):
        both_nan = np.isnan(a) & np.isnan(b)
        d = np.where(both_nan, 0.0, np.abs(a.astype("f8") - b.astype("f8")))
        d = np.nan_to_num(d, nan=np.inf)
        maxdiff = max(maxdiff, float(d.max()))
        ndiff += int((d.max(-1) > 0).sum()); total += d.shape[0] * d.shape[1]
        ok, why = nc.compare(a, b, th)
        if not ok:
            crit_fail.append(f"{n}: {why}")
    ref_fail_mine = [n for n, a in mine if not nc.compare(a, ref[n], th)[0]]
    ref_fail_bug = [n for n, a in bug if not nc.compare(a, ref[n], th)[0]]
    same = not crit_fail and ref_fail_mine == ref_fail_bug
    bad += not same
    print(f"{'ok ' if same else 'BAD'} {c['task']}/{c['name']} vs {c['same_as']}: files {mine_files} (bug {bug_files}); "
          f"{len(mine)} images; max |diff| {maxdiff:.3g}, {ndiff}/{total} pixels differ at all; "
          f"grader criteria mine-vs-bug: {'all pass' if not crit_fail else crit_fail}; "
          f"fail vs reference: mine {len(ref_fail_mine)} images, bug {len(ref_fail_bug)} images, same set {ref_fail_mine == ref_fail_bug}", flush=True)
print(f"{bad} case(s) not matching")
