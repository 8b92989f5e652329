"""What naming the mistake costs (docs/performance.md): each case of tests/named_mistakes/,
staged over the reference, graded in its own process against the goldens, three rounds,
alternating an earlier build (/tmp/grade-base) with this one. Run from the repository root."""
import subprocess, json, time, tomllib, shutil, os, statistics, pathlib
cases = tomllib.loads(open('tests/named_mistakes/cases.toml').read())['case']
rows = []
for c in cases:
    d = f"/tmp/nmc/{c['task']}/{c['name']}"
    shutil.rmtree(d, ignore_errors=True); os.makedirs(d)
    for f in os.listdir('reference_shaders'):
        if f.endswith('.glsl'): shutil.copy(f'reference_shaders/{f}', d)
    for f in os.listdir(f"tests/named_mistakes/{c['task']}/{c['name']}"):
        shutil.copy(f"tests/named_mistakes/{c['task']}/{c['name']}/{f}", d)
    c['dir'] = d
res = {}
for r in range(3):
    for c in cases:
        for b in ['/tmp/grade-base', './target/release/grade']:
            s = time.time()
            out = subprocess.run([b, c['task'], '--shaders', c['dir'], '--goldens', '--out', '/tmp/gn', '--json'], capture_output=True, text=True)
            wall = time.time() - s
            j = json.loads(out.stdout)[0]
            res.setdefault((c['name'], b), []).append((wall, j['timings'].get('mistakes_ms', 0), j['timings']['total_ms'], [m['name'] for m in j.get('mistakes', [])]))
for c in cases:
    b = res[(c['name'], '/tmp/grade-base')]; n = res[(c['name'], './target/release/grade')]
    print(f"{c['task']:13} {c['name']:28} base {statistics.median(x[0] for x in b):.3f}s new {statistics.median(x[0] for x in n):.3f}s naming {statistics.median(x[1] for x in n):6.1f} ms of {statistics.median(x[2] for x in n):6.1f} ms  named {n[0][3]}")
allm = [x[1] for c in cases for x in res[(c['name'], './target/release/grade')]]
print('naming ms median', statistics.median(allm), 'max', max(allm))
