"""Ground truth for the GL-rules corpus: what Mesa's GL compiler says about each case.

For every [[case]] of tests/gl_rules/cases.toml this script takes the reference solution's files of
the case's task (reference_shaders/), overlays the files of the case folder (a case folder holds only
the student files it changes), compiles EVERY stage of the task's [program] exactly as
grader/tasks/TASK.toml lists it (student and framework files, vertex/geometry/fragment) with raw GL
calls on Mesa llvmpipe through EGL, and links them into one program. It prints, per case, the name,
the verdict (`compile_error` with the file, `link_error`, or `ok`) and the first line of Mesa's log.

Run it from anywhere; the Python environment is the one /work/shared/tools/native-gl creates
(moderngl and numpy, in ${XDG_CACHE_HOME:-$HOME/.cache}/native-gl-venv):

  $HOME/.cache/native-gl-venv/bin/python tests/gl_rules/native_check.py            print the verdicts
  $HOME/.cache/native-gl-venv/bin/python tests/gl_rules/native_check.py --check    compare with cases.toml
  $HOME/.cache/native-gl-venv/bin/python tests/gl_rules/native_check.py --log NAME...  full logs of cases

With --check it compares each case's verdict, file and first log line with the recorded `expect`,
`file` and `mesa` fields and exits 1 on any disagreement. Other arguments are case names that
restrict the run. The ground truth was recorded with Mesa 22.3.6 (llvmpipe, LLVM 15); another Mesa
release may word its messages differently.
"""
import ctypes
import pathlib
import sys
import tomllib

import moderngl

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
FRAMEWORK = ROOT / "grader" / "shaders"
REFERENCE = ROOT / "reference_shaders"
TASKS = ROOT / "grader" / "tasks"

# moderngl only makes the EGL context current; every shader call below is a raw GL call.
ctx = moderngl.create_standalone_context(backend="egl", require=450)
egl = ctypes.CDLL("libEGL.so.1")
egl.eglGetProcAddress.restype = ctypes.c_void_p


def fn(name, res, *args):
    address = egl.eglGetProcAddress(name.encode())
    if not address:
        raise RuntimeError(f"eglGetProcAddress({name}) failed")
    return ctypes.CFUNCTYPE(res, *args)(address)


c_uint, c_int = ctypes.c_uint, ctypes.c_int
P_int = ctypes.POINTER(c_int)
glCreateShader = fn("glCreateShader", c_uint, c_uint)
glShaderSource = fn("glShaderSource", None, c_uint, c_int, ctypes.POINTER(ctypes.c_char_p), P_int)
glCompileShader = fn("glCompileShader", None, c_uint)
glGetShaderiv = fn("glGetShaderiv", None, c_uint, c_uint, P_int)
glGetShaderInfoLog = fn("glGetShaderInfoLog", None, c_uint, c_int, P_int, ctypes.c_char_p)
glDeleteShader = fn("glDeleteShader", None, c_uint)
glCreateProgram = fn("glCreateProgram", c_uint)
glAttachShader = fn("glAttachShader", None, c_uint, c_uint)
glLinkProgram = fn("glLinkProgram", None, c_uint)
glGetProgramiv = fn("glGetProgramiv", None, c_uint, c_uint, P_int)
glGetProgramInfoLog = fn("glGetProgramInfoLog", None, c_uint, c_int, P_int, ctypes.c_char_p)
glDeleteProgram = fn("glDeleteProgram", None, c_uint)

GL_COMPILE_STATUS, GL_LINK_STATUS, GL_INFO_LOG_LENGTH = 0x8B81, 0x8B82, 0x8B84
STAGES = {"vertex": 0x8B31, "geometry": 0x8DD9, "fragment": 0x8B30}  # in pipeline order


def _log(getiv, getlog, obj):
    n = c_int()
    getiv(obj, GL_INFO_LOG_LENGTH, ctypes.byref(n))
    buf = ctypes.create_string_buffer(max(n.value, 1))
    getlog(obj, len(buf), None, buf)
    return buf.value.decode("utf-8", "replace")


def compile_shader(stage, source):
    sh = glCreateShader(STAGES[stage])
    src = (ctypes.c_char_p * 1)(source)
    length = (c_int * 1)(len(source))  # explicit length: sources are bytes, CRLF and UTF-8 kept as is
    glShaderSource(sh, 1, src, length)
    glCompileShader(sh)
    ok = c_int()
    glGetShaderiv(sh, GL_COMPILE_STATUS, ctypes.byref(ok))
    return sh, bool(ok.value), _log(glGetShaderiv, glGetShaderInfoLog, sh)


def first_line(log):
    return next((line.strip() for line in log.splitlines() if line.strip()), "")


def task_files(task_name, folder):
    """[(stage, student file name or None, path)] in pipeline order, as the task's [program] lists them."""
    task = tomllib.loads((TASKS / f"{task_name}.toml").read_text())
    files = []
    for stage in STAGES:
        where = task["program"].get(stage)
        if where is None:
            continue
        kind, name = where.split(":", 1)
        if kind == "framework":
            files.append((stage, None, FRAMEWORK / name))
        elif kind == "student":
            path = folder / name if (folder / name).exists() else REFERENCE / name
            files.append((stage, name, path))
        else:
            raise ValueError(f"{task_name}: unknown source kind {kind!r}")
    return files


def run_case(case):
    """Returns (verdict, file or None, first log line, full log)."""
    folder = HERE / case["name"]
    if not folder.is_dir():
        raise FileNotFoundError(f"case folder {folder} is missing")
    files = task_files(case["task"], folder)
    expected_names = {name for _, name, _ in files if name}
    strays = sorted(p.name for p in folder.iterdir() if p.name not in expected_names)
    if strays:
        raise ValueError(f"case {case['name']}: files the task does not name: {strays}")
    return build(files, case.get("file"))


def build(files, link_file=None):
    """Compiles every stage of files (task_files' list) and links them; see run_case."""
    shaders, result = [], None
    for stage, name, path in files:
        sh, ok, log = compile_shader(stage, path.read_bytes())
        shaders.append(sh)
        if not ok and result is None:  # the first stage (in pipeline order) that fails
            result = ("compile_error", name or f"framework:{path.name}", first_line(log), log)
    if result is None:
        prog = glCreateProgram()
        for sh in shaders:
            glAttachShader(prog, sh)
        glLinkProgram(prog)
        ok = c_int()
        glGetProgramiv(prog, GL_LINK_STATUS, ctypes.byref(ok))
        log = _log(glGetProgramiv, glGetProgramInfoLog, prog)
        glDeleteProgram(prog)
        if ok.value:
            result = ("ok", None, "ok", log)
        else:
            # Link errors are reported against the task's (first) student file unless the case names one.
            student = next(name for _, name, _ in files if name)
            result = ("link_error", link_file or student, first_line(log), log)
    for sh in shaders:
        glDeleteShader(sh)
    return result


def main(argv):
    check = "--check" in argv
    show_log = "--log" in argv
    only = [a for a in argv if not a.startswith("--")]
    cases = tomllib.loads((HERE / "cases.toml").read_text())["case"]
    names = [c["name"] for c in cases]
    dupes = {n for n in names if names.count(n) > 1}
    if dupes:
        print(f"duplicate case names: {sorted(dupes)}")
        return 1
    unknown = set(only) - set(names)
    if unknown:
        print(f"no such case: {sorted(unknown)}")
        return 1
    folders = {p.name for p in HERE.iterdir() if p.is_dir() and not p.name.startswith((".", "_"))}
    orphans = sorted(folders - set(names))
    bad = 0
    if orphans and check:
        print(f"BAD case folders not in cases.toml: {orphans}")
        bad += 1
    if check:
        # Every case starts from the reference solution, which must itself compile and link.
        for task in sorted({c["task"] for c in cases}):
            verdict, _, line, _ = build(task_files(task, REFERENCE))
            if verdict != "ok":
                print(f"BAD reference solution of {task}: {verdict}: {line}")
                bad += 1
    counts = {}
    for case in cases:
        if only and case["name"] not in only:
            continue
        verdict, file, line, log = run_case(case)
        counts[verdict] = counts.get(verdict, 0) + 1
        where = f" in {file}" if verdict == "compile_error" else ""
        mark = ""
        if check:
            problems = []
            if verdict != case["expect"]:
                problems.append(f"expect {case['expect']}")
            if verdict == "compile_error" and file != case.get("file"):
                problems.append(f"file {case.get('file')}")
            if line != case["mesa"]:
                problems.append(f"mesa {case['mesa']!r}")
            mark = "BAD " if problems else "ok  "
            bad += bool(problems)
            if problems:
                line += "   <-- recorded: " + "; ".join(problems)
        print(f"{mark}{case['name']} [{case['task']}]: {verdict}{where}: {line}")
        if show_log and log.strip():
            print("    " + log.strip().replace("\n", "\n    "))
    summary = ", ".join(f"{n} {v}" for v, n in sorted(counts.items()))
    print(f"{sum(counts.values())} case(s): {summary}")
    if check:
        print(f"{bad} disagreement(s) with cases.toml")
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
