"""Ground truth for tests/gl_rules/interface_probes.toml: how Mesa's linker meets one stage's
outputs with the next one's inputs (blocks by location or name, their members' qualifiers,
`sample` on plain varyings, nameless blocks' members), in small vertex/geometry/fragment
programs of their own. Each [[probe]] holds the stages' text and `mesa`, the first error
line of Mesa's link log or "ok"; tests/gl_rules.rs grades each probe's program with the
grader's front end and expects the same verdict.

  $HOME/.cache/native-gl-venv/bin/python tests/gl_rules/interface_probes.py           print the verdicts
  $HOME/.cache/native-gl-venv/bin/python tests/gl_rules/interface_probes.py --check   compare with the file

Recorded with Mesa 22.3.6 (llvmpipe, OpenGL 4.5 core through EGL).
"""
import pathlib
import sys
import tomllib

import moderngl

HERE = pathlib.Path(__file__).resolve().parent
probes = tomllib.loads((HERE / "interface_probes.toml").read_text())["probe"]
ctx = moderngl.create_standalone_context(backend="egl", require=450)
wrong = 0
for probe in probes:
    try:
        ctx.program(
            vertex_shader=probe["vertex"],
            geometry_shader=probe.get("geometry"),
            fragment_shader=probe["fragment"],
        )
        said = "ok"
    except Exception as e:
        lines = [l.strip() for l in str(e).splitlines() if "error" in l.lower()]
        said = lines[0] if lines else str(e).strip().splitlines()[0]
    agrees = said == probe["mesa"]
    wrong += not agrees
    print(f"{'  ' if agrees else '!!'} {probe['name']:45s} {said}")
if "--check" in sys.argv:
    print(f"{len(probes)} probe(s), {wrong} disagreement(s) with interface_probes.toml")
    sys.exit(1 if wrong else 0)
