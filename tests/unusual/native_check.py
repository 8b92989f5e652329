"""Native proof of the unusual-GLSL corpus (tests/unusual): every case must compile, link and render like the
reference on native OpenGL (Mesa llvmpipe through EGL), without the grader. Adapted from
tests/fidelity/native_check.py (same scene, same renders, same comparison); in addition, each case's program is
first compiled and linked with raw GL calls and Mesa's info log is printed on failure (--log prints it always).

It rebuilds the lab scene (grader/scenes/lab.toml: meshes, checker textures, procedural skybox, cube
cameras), links each case's student files with the framework shaders as grader/tasks/T.toml says, and
renders what the grader renders (task1: the three main views, with the six-pass cube map as
environment_map; the layered tasks: the six faces of one layered draw set), with REAL geometry shaders
and gl_Layer. Every image is compared with the reference solution's, rendered the same way, with the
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
import math
import pathlib
import sys
import tomllib

import moderngl
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
UNUSUAL = ROOT / "tests" / "unusual"
NEAR, FAR = 0.05, 100.0

ctx = moderngl.create_standalone_context(backend="egl", require=450)
egl = ctypes.CDLL("libEGL.so.1")
egl.eglGetProcAddress.restype = ctypes.c_void_p


def glfn(name, res, *args):
    return ctypes.CFUNCTYPE(res, *args)(egl.eglGetProcAddress(name.encode()))


c_uint, c_int, c_void_p = ctypes.c_uint, ctypes.c_int, ctypes.c_void_p
glEnable = glfn("glEnable", None, c_uint)
glGenTextures = glfn("glGenTextures", None, c_int, ctypes.POINTER(c_uint))
glBindTexture = glfn("glBindTexture", None, c_uint, c_uint)
glTexStorage3D = glfn("glTexStorage3D", None, c_uint, c_int, c_uint, c_int, c_int, c_int)
glGenFramebuffers = glfn("glGenFramebuffers", None, c_int, ctypes.POINTER(c_uint))
glBindFramebuffer = glfn("glBindFramebuffer", None, c_uint, c_uint)
glFramebufferTexture = glfn("glFramebufferTexture", None, c_uint, c_uint, c_uint, c_int)
glCheckFramebufferStatus = glfn("glCheckFramebufferStatus", c_uint, c_uint)
glEnable(0x884F)  # GL_TEXTURE_CUBE_MAP_SEAMLESS

# Raw compile and link, to report Mesa's own info log.
c_char_p = ctypes.c_char_p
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


# ---------------------------------------------------------------- meshes (src/render/mesh.rs)


def sphere(segments, rings):
    v = []
    for ring in range(rings + 1):
        vv = ring / rings
        th = vv * math.pi
        for seg in range(segments + 1):
            u = seg / segments
            ph = u * 2 * math.pi
            n = [math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph)]
            v.append(n + n + [u, vv])
    idx = []
    row = segments + 1
    for ring in range(rings):
        for seg in range(segments):
            a = ring * row + seg
            b = a + row
            idx += [a, b, a + 1, a + 1, b, b + 1]
    return np.array(v, "f4"), np.array(idx, "u4")


CUBE_FACES = [
    ([1, 0, 0], [0, 0, -1], [0, 1, 0]),
    ([-1, 0, 0], [0, 0, 1], [0, 1, 0]),
    ([0, 1, 0], [1, 0, 0], [0, 0, -1]),
    ([0, -1, 0], [1, 0, 0], [0, 0, 1]),
    ([0, 0, 1], [1, 0, 0], [0, 1, 0]),
    ([0, 0, -1], [-1, 0, 0], [0, 1, 0]),
]


def cube(flip_normals=False):
    v, idx = [], []
    for n, r, up in CUBE_FACES:
        base = len(v)
        for u, w in [(0, 0), (1, 0), (1, 1), (0, 1)]:
            x, y = u * 2 - 1, w * 2 - 1
            p = [n[k] + r[k] * x + up[k] * y for k in range(3)]
            nn = [-c for c in n] if flip_normals else list(n)
            v.append(p + nn + [u, 1 - w])
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return np.array(v, "f4"), np.array(idx, "u4")


def torus(major, minor, segments, sides):
    v = []
    for i in range(segments + 1):
        u = i / segments
        ph = u * 2 * math.pi
        sp, cp = math.sin(ph), math.cos(ph)
        for j in range(sides + 1):
            w = j / sides
            th = w * 2 * math.pi
            st, ct = math.sin(th), math.cos(th)
            n = [ct * cp, st, -ct * sp]
            p = [(major + minor * ct) * cp, minor * st, -(major + minor * ct) * sp]
            v.append(p + n + [u * 4, w])
    idx = []
    row = sides + 1
    for i in range(segments):
        for j in range(sides):
            a = i * row + j
            b = a + row
            idx += [a, a + 1, b, b, a + 1, b + 1]
    return np.array(v, "f4"), np.array(idx, "u4")


def build_mesh(spec):
    kind = spec["kind"]
    if kind == "sphere":
        return sphere(spec.get("segments", 32), spec.get("rings", 16))
    if kind == "cube":
        return cube()
    return torus(spec.get("major", 1.0), spec.get("minor", 0.35), spec.get("segments", 32), spec.get("sides", 16))


# ---------------------------------------------------------------- textures (src/render/textures.rs)

HUES = [[0.85, 0.20, 0.15], [0.15, 0.70, 0.80], [0.25, 0.80, 0.20], [0.80, 0.25, 0.75], [0.20, 0.30, 0.90], [0.90, 0.75, 0.15]]


def skybox_faces(size):
    faces = []
    c = (np.arange(size) + 0.5) / size
    s, t = np.meshgrid(c, c)  # s along x (columns), t along y (rows)
    for f in range(6):
        ramp = 0.35 + 0.65 * s
        stripe = np.where(np.modf(t * (f + 2))[0] < 0.5, 1.0, 0.6)
        rgb = np.stack([HUES[f][k] * ramp * stripe for k in range(3)], -1)
        marker = (s >= 0.1) & (s < 0.3) & (t >= 0.1) & (t < 0.22)
        rgb[marker] = 1.0
        faces.append(np.concatenate([rgb, np.ones((size, size, 1))], -1).astype("f4"))
    return faces


def checker(size, cells, a, b):
    c = (np.arange(size) + 0.5) / size
    u, v = np.meshgrid(c, c)
    cell = ((u * cells).astype(int) + (v * cells).astype(int)) % 2
    base = np.where(cell[..., None] == 0, np.array(a), np.array(b))
    rgb = base * (0.6 + 0.4 * u)[..., None]
    rgb[(u < 0.2) & (v < 0.2)] = 1.0
    return np.concatenate([rgb, np.ones((size, size, 1))], -1).astype("f4")


# ---------------------------------------------------------------- matrices


def rot(axis, a):
    c, s = math.cos(a), math.sin(a)
    m = np.identity(4)
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def model_matrix(obj):
    rx, ry, rz = [math.radians(d) for d in obj.get("rotation_degrees", [0, 0, 0])]
    t = np.identity(4)
    t[:3, 3] = obj.get("position", [0, 0, 0])
    s = np.diag(list(obj.get("scale", [1, 1, 1])) + [1])
    return t @ rot("x", rx) @ rot("y", ry) @ rot("z", rz) @ s


def look_at(eye, target, up):
    eye, target, up = (np.array(x, float) for x in (eye, target, up))
    f = target - eye
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.identity(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fovy, aspect):
    t = 1 / math.tan(fovy / 2)
    return np.array([[t / aspect, 0, 0, 0], [0, t, 0, 0], [0, 0, (FAR + NEAR) / (NEAR - FAR), 2 * FAR * NEAR / (NEAR - FAR)], [0, 0, -1, 0]])


FACE_CAMERAS = [((1, 0, 0), (0, -1, 0)), ((-1, 0, 0), (0, -1, 0)), ((0, 1, 0), (0, 0, 1)), ((0, -1, 0), (0, 0, -1)), ((0, 0, 1), (0, -1, 0)), ((0, 0, -1), (0, -1, 0))]


def mat_bytes(*ms):
    return b"".join(np.asarray(m, "f4").T.tobytes() for m in ms)


def vec3_bytes(v):
    return np.array(list(v) + [0.0], "f4").tobytes()


# ---------------------------------------------------------------- scene

SCENE = tomllib.loads((ROOT / "grader/scenes/lab.toml").read_text())
CENTRE = np.array(SCENE.get("cube_center", [0, 0, 0]), float)
FACE_VIEWS = [look_at(CENTRE, CENTRE + np.array(f), u) for f, u in FACE_CAMERAS]
CUBE_PROJ = perspective(math.pi / 2, 1.0)
CUBE_UBO = ctx.buffer(mat_bytes(CUBE_PROJ, *FACE_VIEWS) + vec3_bytes(CENTRE))

SKY = skybox_faces(SCENE["skybox"]["size"])
SKY_TEX = ctx.texture_cube((SCENE["skybox"]["size"],) * 2, 4, b"".join(f.tobytes() for f in SKY), dtype="f4")
BLANK_TEX = ctx.texture((1, 1), 4, np.ones(4, "f4").tobytes(), dtype="f4")


def setup_sampler(tex):
    tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    tex.repeat_x = False
    tex.repeat_y = False


setup_sampler(SKY_TEX)
setup_sampler(BLANK_TEX)


class Mesh:
    def __init__(self, verts, idx):
        self.vbo = ctx.buffer(verts.tobytes())
        self.ibo = ctx.buffer(idx.tobytes())
        self.count = len(idx)


class Obj:
    def __init__(self, spec):
        self.mesh = Mesh(*build_mesh(spec["mesh"]))
        m = model_matrix(spec)
        self.model_ubo = ctx.buffer(mat_bytes(m, np.linalg.inv(m).T))
        self.material = spec.get("material_color", [1, 1, 1])
        self.reflectivity = spec.get("reflectivity", 0.0)
        tex = spec.get("texture")
        if tex:
            size = tex.get("size", 64)
            self.texture = ctx.texture((size, size), 4, checker(size, tex.get("cells", 8), *tex["colors"]).tobytes(), dtype="f4")
            setup_sampler(self.texture)
        else:
            self.texture = BLANK_TEX
        self.use_texture = tex is not None


OBJECTS = [Obj(o) for o in SCENE["objects"]]
CENTRAL = Obj(SCENE["central"])
SKY_MESH = Mesh(*cube(flip_normals=True))

# ---------------------------------------------------------------- programs

_programs = {}


def program(files):
    """files: {'vertex': path, 'geometry': path?, 'fragment': path}"""
    key = tuple(sorted((k, str(v)) for k, v in files.items()))
    if key not in _programs:
        kw = {}
        for stage, path in files.items():
            kw[{"vertex": "vertex_shader", "geometry": "geometry_shader", "fragment": "fragment_shader"}[stage]] = pathlib.Path(path).read_bytes().decode("utf-8")
        _programs[key] = ctx.program(**kw)
    return _programs[key]


def draw(prog, mesh, camera_ubo=None, obj=None, instances=1, env_tex=None):
    # Bound by name, as the grader does.
    for name, binding in (("CameraData", 0), ("ModelData", 1), ("CubeMapData", 2)):
        if name in prog:
            prog[name].binding = binding
    if camera_ubo is not None:
        camera_ubo.bind_to_uniform_block(0)
    if obj is not None:
        obj.model_ubo.bind_to_uniform_block(1)
    CUBE_UBO.bind_to_uniform_block(2)
    for name, unit in (("environment_map", 0), ("object_texture", 1), ("skybox_texture", 2)):
        if name in prog:
            prog[name].value = unit
    (obj.texture if obj else BLANK_TEX).use(1)
    SKY_TEX.use(2)
    if env_tex is not None:
        env_tex.use(0)
    if obj is not None:
        for name, value in (("material_color", tuple(obj.material)), ("reflectivity", obj.reflectivity), ("use_texture", obj.use_texture)):
            if name in prog:
                prog[name].value = value
    fmt, names = [], []
    for name, n in (("position", 3), ("normal", 3), ("tex_coord", 2)):
        if name in prog:
            fmt.append(f"{n}f")
            names.append(name)
        else:
            fmt.append(f"{n * 4}x")
    vao = ctx.vertex_array(prog, [(mesh.vbo, " ".join(fmt), *names)], index_buffer=mesh.ibo, index_element_size=4)
    vao.render(moderngl.TRIANGLES, instances=instances)
    vao.release()


def camera_ubo(projection, view, eye):
    return ctx.buffer(mat_bytes(projection, view) + vec3_bytes(eye))


FRAMEWORK = ROOT / "grader/shaders"
SKYBOX_PROG = dict(vertex=FRAMEWORK / "skybox_vertex.glsl", fragment=FRAMEWORK / "skybox_fragment.glsl")
OBJECT_PROG = dict(vertex=FRAMEWORK / "object_vertex.glsl", fragment=FRAMEWORK / "object_fragment.glsl")


def single_target(size):
    color = ctx.texture((size, size), 4, dtype="f4")
    depth = ctx.depth_texture((size, size))
    return color, ctx.framebuffer(color_attachments=[color], depth_attachment=depth)


def begin(fbo, size):
    fbo.use()
    ctx.viewport = (0, 0, size, size)
    ctx.enable(moderngl.DEPTH_TEST)
    ctx.disable(moderngl.CULL_FACE)
    ctx.depth_func = "<="
    fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)


def read(color, size, layers=1):
    return np.frombuffer(color.read(), "f4").reshape(layers, size, size, 4).copy()


_env = {}


def environment(size):
    """The six-pass update of skybox + objects (the cube map task 1 samples)."""
    if size not in _env:
        color, fbo = single_target(size)
        faces = []
        for f in range(6):
            begin(fbo, size)
            cam = camera_ubo(CUBE_PROJ, FACE_VIEWS[f], CENTRE)
            draw(program(SKYBOX_PROG), SKY_MESH, cam)
            for o in OBJECTS:
                draw(program(OBJECT_PROG), o.mesh, cam, o)
            faces.append(read(color, size)[0])
        tex = ctx.texture_cube((size, size), 4, b"".join(f.tobytes() for f in faces), dtype="f4")
        setup_sampler(tex)
        _env[size] = tex
    return _env[size]


def layered_target(size):
    color = ctx.texture_array((size, size, 6), 4, dtype="f4")
    depth = c_uint()
    glGenTextures(1, ctypes.byref(depth))
    glBindTexture(0x8C1A, depth.value)
    glTexStorage3D(0x8C1A, 1, 0x8CAC, size, size, 6)
    fbo_id = c_uint()
    glGenFramebuffers(1, ctypes.byref(fbo_id))
    glBindFramebuffer(0x8D40, fbo_id.value)
    glFramebufferTexture(0x8D40, 0x8CE0, color.glo, 0)
    glFramebufferTexture(0x8D40, 0x8D00, depth.value, 0)
    assert glCheckFramebufferStatus(0x8D40) == 0x8CD5, "incomplete layered framebuffer"
    return color, ctx.detect_framebuffer(fbo_id.value)


def task_files(task, folder):
    files = {}
    for stage, where in task["program"].items():
        kind, name = where.split(":", 1)
        if kind == "framework":
            files[stage] = FRAMEWORK / name
        else:
            # A case folder holds only the files it changes; the rest are the reference's.
            files[stage] = folder / name if (folder / name).exists() else ROOT / "reference_shaders" / name
    return files


def render(task, folder):
    files = task_files(task, folder)
    prog = program(files)
    if task["method"]["kind"] == "reflection":
        size = task["render"]["view_size"]
        env = environment(task["render"]["cube_size"])
        color, fbo = single_target(size)
        images = []
        for cam in SCENE["cameras"]:
            view = look_at(cam["eye"], cam["target"], cam.get("up", [0, 1, 0]))
            ubo = camera_ubo(perspective(math.radians(cam.get("fov_degrees", 50.0)), 1.0), view, cam["eye"])
            begin(fbo, size)
            draw(program(SKYBOX_PROG), SKY_MESH, ubo, env_tex=env)
            for o in OBJECTS:
                draw(program(OBJECT_PROG), o.mesh, ubo, o, env_tex=env)
            draw(prog, CENTRAL.mesh, ubo, CENTRAL, env_tex=env)
            images.append(read(color, size)[0])
        return images
    size = task["render"]["cube_size"]
    color, fbo = layered_target(size)
    begin(fbo, size)
    instances = task["method"]["instances"]
    if task["method"]["draw"] == "skybox":
        draw(prog, SKY_MESH, instances=instances)
    else:
        for o in OBJECTS:
            draw(prog, o.mesh, obj=o, instances=instances)
    faces = read(color, size, 6)
    return [faces[f] for f in range(6)]


def six_pass(task):
    """The baseline of a layered task: the framework shaders, six passes."""
    size = task["render"]["cube_size"]
    color, fbo = single_target(size)
    faces = []
    for f in range(6):
        begin(fbo, size)
        cam = camera_ubo(CUBE_PROJ, FACE_VIEWS[f], CENTRE)
        if task["method"]["draw"] == "skybox":
            draw(program(SKYBOX_PROG), SKY_MESH, cam)
        else:
            for o in OBJECTS:
                draw(program(OBJECT_PROG), o.mesh, cam, o)
        faces.append(read(color, size)[0])
    return faces


# ---------------------------------------------------------------- comparison (src/compare/metrics.rs, without FLIP)


def largest_cluster(mask):
    h, w = mask.shape
    seen = np.zeros_like(mask)
    best = 0
    for y0, x0 in zip(*np.nonzero(mask)):
        if seen[y0, x0]:
            continue
        seen[y0, x0] = True
        stack, size = [(y0, x0)], 0
        while stack:
            y, x = stack.pop()
            size += 1
            for ny in range(max(y - 1, 0), min(y + 2, h)):
                for nx in range(max(x - 1, 0), min(x + 2, w)):
                    if mask[ny, nx] and not seen[ny, nx]:
                        seen[ny, nx] = True
                        stack.append((ny, nx))
        best = max(best, size)
    return best


def compare(actual, expected, th):
    a, e = actual[..., :3].astype("f8"), expected[..., :3].astype("f8")
    if not np.isfinite(actual).all():
        return False, "non-finite pixels"
    t, n = th["pixel_error"], th["position_tolerance_px"]
    d = np.abs(a - e)
    err = d.max(-1)
    mean = d.mean()
    h, w = err.shape

    def has_match(p_img, q_img):
        # for each pixel of p_img: is some q_img pixel within the window within t on every channel?
        found = np.zeros((h, w), bool)
        pad = np.pad(q_img, ((n, n), (n, n), (0, 0)), constant_values=np.nan)
        for dy in range(-n, n + 1):
            for dx in range(-n, n + 1):
                q = pad[n + dy:n + dy + h, n + dx:n + dx + w]
                found |= (np.abs(p_img - q) <= t).all(-1)
        return found

    bad = (err > t) & (~has_match(a, e) | ~has_match(e, a))
    share = bad.sum() / bad.size
    cluster = largest_cluster(bad)
    ok = share <= th["max_bad_share"] and cluster <= th["max_bad_cluster_px"] and mean <= th["max_mean_error"]
    return ok, f"bad {share:.4f} cluster {cluster} mean {mean:.4f}"


# ---------------------------------------------------------------- main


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
    reference = render(task, ROOT / "reference_shaders")
    if task["method"]["kind"] == "layered":
        for f, (r, s) in enumerate(zip(reference, six_pass(task))):
            ok, why = compare(r, s, th)
            if not ok:
                print(f"{name}: WARNING reference face {f} differs from the six passes: {why}")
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
            results = [compare(a, e, th) for a, e in zip(images, reference)]
            passed = all(ok for ok, _ in results)
            worst = next((why for ok, why in results if not ok), max(results, key=lambda r: r[1])[1])
            failed_faces = [i for i, (ok, _) in enumerate(results) if not ok]
        except Exception as exc:  # a compile or link error fails the case, as it would in the grader
            passed, worst, failed_faces = False, f"error: {str(exc).splitlines()[0][:120]}", []
        verdict = "pass" if passed else "fail"
        mark = "ok " if verdict == case["expect"] else "BAD"
        wrong += verdict != case["expect"]
        print(f"{mark} {name}/{case['name']}: expect {case['expect']}, got {verdict} (failing images {failed_faces}; {worst})")
        if log and (show_log or not linked):
            print(log)
    return wrong, count


if __name__ == "__main__":
    args = sys.argv[1:]
    show_log = "--log" in args
    names = [a for a in args if a != "--log"] or ["task1", "task2", "task2-skybox", "task3", "task3-skybox", "task4", "task4-skybox", "task5", "task5-skybox"]
    results = [check_task(n, show_log) for n in names]
    total, cases = sum(r[0] for r in results), sum(r[1] for r in results)
    print(f"{cases} case(s) checked, {total} with an unexpected verdict")
    sys.exit(1 if total else 0)
