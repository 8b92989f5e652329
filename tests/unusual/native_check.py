"""Native proof of the unusual-GLSL corpus (tests/unusual): every case must compile, link and render like the
reference on native OpenGL (Mesa llvmpipe through EGL), without the grader. The scenes, renders and
comparison are tests/fidelity/native_check.py's own, imported; in addition, each case's program is first
compiled and linked with raw GL calls and Mesa's info log is printed on failure (--log prints it always).

It renders what the grader renders, in every scene a task names and with every varying check (see
tests/fidelity/native_check.py), with REAL geometry shaders and gl_Layer. Every image is compared with the reference solution's, rendered the same way, with the
grader's criteria except FLIP (max RGB error > pixel_error with a +-1 px search both ways, bad share,
largest 8-connected bad cluster, mean error, NaN/Inf). A case passes when every image passes.

GL conventions stand in for wgpu's (no y flip in cube_projection, GL's -1..1 depth); both sides of a
comparison use the same ones, so the verdicts carry over wherever the bug does not depend on them.

  ~/.cache/native-gl-venv/bin/python tests/unusual/native_check.py [--log] [TASK...]   (from the repository root;
  the virtual environment is the one ../shared/tools/native-gl creates: moderngl and numpy)
Sources are passed to GL byte for byte (CRLF, no trailing newline and UTF-8 comments reach Mesa unchanged).
Prints one line per case: the expectation, the verdict, and the worst face's numbers.
"""
import ctypes
import pathlib
import sys
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "fidelity"))
from native_check import FACE_NAMES, compare, glfn, image_name, render, scene, six_pass, task_files  # noqa: E402

UNUSUAL = ROOT / "tests" / "unusual"

# Raw compile and link, to report Mesa's own info log.
c_uint, c_int, c_char_p = ctypes.c_uint, ctypes.c_int, ctypes.c_char_p
glCreateShader = glfn("glCreateShader", c_uint, c_uint)
glShaderSource = glfn("glShaderSource", None, c_uint, c_int, ctypes.POINTER(c_char_p), ctypes.POINTER(c_int))
glCompileShader = glfn("glCompileShader", None, c_uint)
glGetShaderiv = glfn("glGetShaderiv", None, c_uint, c_uint, ctypes.POINTER(c_int))
glGetShaderInfoLog = glfn("glGetShaderInfoLog", None, c_uint, c_int, ctypes.POINTER(c_int), c_char_p)
glDeleteShader = glfn("glDeleteShader", None, c_uint)
glCreateProgram = glfn("glCreateProgram", c_uint)
glAttachShader = glfn("glAttachShader", None, c_uint, c_uint)
glLinkProgram = glfn("glLinkProgram", None, c_uint)
glGetProgramiv = glfn("glGetProgramiv", None, c_uint, c_uint, ctypes.POINTER(c_int))
glGetProgramInfoLog = glfn("glGetProgramInfoLog", None, c_uint, c_int, ctypes.POINTER(c_int), c_char_p)
glDeleteProgram = glfn("glDeleteProgram", None, c_uint)
GL_STAGES = {"vertex": 0x8B31, "geometry": 0x8DD9, "fragment": 0x8B30}


def compile_and_link(files):
    """Compiles every stage and links them with Mesa. Returns (ok, log): the info logs, stage by stage."""
    logs, ok, shaders = [], True, []
    for stage, path in files.items():
        src = pathlib.Path(path).read_bytes()
        sh = glCreateShader(GL_STAGES[stage])
        glShaderSource(sh, 1, (c_char_p * 1)(src), (c_int * 1)(len(src)))
        glCompileShader(sh)
        status, buf = c_int(), ctypes.create_string_buffer(16384)
        glGetShaderiv(sh, 0x8B81, ctypes.byref(status))  # GL_COMPILE_STATUS
        glGetShaderInfoLog(sh, len(buf), None, buf)
        if buf.value.strip():
            logs.append(f"  [{stage} {pathlib.Path(path).name} compile] " + buf.value.decode(errors="replace").strip())
        ok &= bool(status.value)
        shaders.append(sh)
    if ok:
        prog = glCreateProgram()
        for sh in shaders:
            glAttachShader(prog, sh)
        glLinkProgram(prog)
        status, buf = c_int(), ctypes.create_string_buffer(16384)
        glGetProgramiv(prog, 0x8B82, ctypes.byref(status))  # GL_LINK_STATUS
        glGetProgramInfoLog(prog, len(buf), None, buf)
        if buf.value.strip():
            logs.append("  [link] " + buf.value.decode(errors="replace").strip())
        ok &= bool(status.value)
        glDeleteProgram(prog)
    for sh in shaders:
        glDeleteShader(sh)
    return ok, "\n".join(logs)


def check_case_folder(task, folder):
    """A case folder must hold at least one file, and only student files of its task (a misspelt name would
    otherwise silently fall back to the reference and pass)."""
    student = {w.split(":", 1)[1] for w in task["program"].values() if w.startswith("student:")}
    present = {p.name for p in folder.iterdir()} if folder.is_dir() else set()
    if not present:
        return "empty or missing case folder"
    if present - student:
        return f"not a student file of the task: {sorted(present - student)}"
    return None


def check_task(name, show_log=False):
    task = tomllib.loads((ROOT / "grader/tasks" / f"{name}.toml").read_text())
    th = task["thresholds"]
    reference = dict(render(task, ROOT / "reference_shaders"))
    if task["method"]["kind"] == "layered":
        for index, scene_name in enumerate(task["scenes"]):
            for f, s in enumerate(six_pass(task, scene(scene_name))):
                face = image_name(task, index, None, FACE_NAMES[f])
                ok, why = compare(reference[face], s, th)
                if not ok:
                    print(f"{name}: WARNING reference face {face} differs from the six passes: {why}")
    cases_file = UNUSUAL / name / "cases.toml"
    if not cases_file.exists():
        print(f"{name}: no cases.toml")
        return 0, 0
    wrong = count = 0
    for case in tomllib.loads(cases_file.read_text())["case"]:
        count += 1
        folder = UNUSUAL / name / case["name"]
        problem = check_case_folder(task, folder)
        linked, log = compile_and_link(task_files(task, folder)) if problem is None else (False, "")
        try:
            if problem:
                raise RuntimeError(problem)
            if not linked:
                raise RuntimeError("Mesa refused to compile or link it")
            images = render(task, folder)
            results = [(n, *compare(a, reference[n], th)) for n, a in images]
            passed = all(ok for _, ok, _ in results)
            worst = next((f"{n}: {why}" for n, ok, why in results if not ok), results[0][2])
            failed = [n for n, ok, _ in results if not ok]
        except Exception as exc:  # a compile or link error fails the case, as it would in the grader
            passed, worst, failed = False, f"error: {str(exc).splitlines()[0][:120]}", []
        verdict = "pass" if passed else "fail"
        mark = "ok " if verdict == case["expect"] else "BAD"
        wrong += verdict != case["expect"]
        print(f"{mark} {name}/{case['name']}: expect {case['expect']}, got {verdict} (failing images {failed}; {worst})")
        if log and (show_log or not linked):
            print(log)
    return wrong, count


if __name__ == "__main__":
    args = sys.argv[1:]
    show_log = "--log" in args
    names = [a for a in args if a != "--log"] or ["task1", "task2", "task2-skybox", "task3", "task3-skybox", "task4", "task4-skybox", "task5", "task5-skybox", "billboards"]
    results = [check_task(n, show_log) for n in names]
    total, cases = sum(r[0] for r in results), sum(r[1] for r in results)
    print(f"{cases} case(s) checked, {total} with an unexpected verdict")
    sys.exit(1 if total else 0)
