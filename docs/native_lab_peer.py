"""The like-for-like native peer: `grade bench`'s own work, drawn by native OpenGL.

The notes' anchor (`../shared/tools/native_gl_methods.py`) times the five cube-map
methods with shaders of its own: untextured, a colour per vertex, one matrix per vertex,
RGBA8 faces. `grade bench` draws the lab's shaders instead (the reference solutions and
the framework's shaders, textured, a projection times a view per vertex) into RGBA16F
faces, which is more work per update, so the anchor's figures say how fast native GL is
at a lighter job. This script draws exactly what `grade bench` draws -- the scene it
exports (`grade bench --triangles N --export-scene DIR`), the same GLSL files compiled
by Mesa's own GL compiler, the same formats (RGBA16F colour, 32-bit float depth, a
linearly filtered RGBA16F texture) -- with real geometry shaders on Mesa llvmpipe.

    grade bench --triangles 120000 --export-scene /tmp/scene
    /tmp/native-gl-venv/bin/python docs/native_lab_peer.py /tmp/scene [--size 256] [--reps 5]
        [--shaders reference_shaders] [--framework grader/shaders]

With `--shaders docs/anchor-workload/shaders --framework docs/anchor-workload/framework`
it draws the anchor's own shaders, translated to the lab's interface, instead.

(`/tmp/native-gl-venv` is the environment `../shared/tools/native-gl` makes on first
use: moderngl and numpy.) It prints one line per method in the anchor's format, then
checks that the four layered methods fill the faces as the six passes do.
"""
import argparse
import ctypes
import json
import time
from ctypes import c_uint
from pathlib import Path

import moderngl
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
ap = argparse.ArgumentParser()
ap.add_argument("scene", type=Path)
ap.add_argument("--size", type=int, default=256)
ap.add_argument("--reps", type=int, default=5)
ap.add_argument("--shaders", type=Path, default=ROOT / "reference_shaders")
ap.add_argument("--framework", type=Path, default=ROOT / "grader" / "shaders")
a = ap.parse_args()

ctx = moderngl.create_standalone_context(backend="egl", require=450)
scene = json.loads((a.scene / "scene.json").read_text())
vertices = (a.scene / "vertices.bin").read_bytes()
indices = (a.scene / "indices.bin").read_bytes()
vbo, ibo = ctx.buffer(vertices), ctx.buffer(indices)

# The blocks in std140: matrices are column-major, as exported; a vec3 takes 16 bytes.
def mat(m):
    return np.array(m, "f4").tobytes()
vec3 = np.zeros(4, "f4").tobytes()
model = ctx.buffer(mat(scene["model"]) + mat(scene["normal_matrix"]))
cube = ctx.buffer(mat(scene["cube_projection"]) + b"".join(mat(v) for v in scene["cube_views"]) + vec3)
cameras = [ctx.buffer(mat(scene["cube_projection"]) + mat(view) + vec3) for view in scene["cube_views"]]

tw, th = scene["texture_size"]
texels = np.frombuffer((a.scene / "texture.bin").read_bytes(), "f4").astype("f2")
texture = ctx.texture((tw, th), 4, texels.tobytes(), dtype="f2")
texture.filter = (moderngl.LINEAR, moderngl.LINEAR)

# The layered target: six RGBA16F layers and six layers of 32-bit float depth, bound whole
# for the layered methods and one layer at a time for the six passes. moderngl cannot
# attach an array texture, so the framebuffers are made with raw GL.
S = a.size
colour = ctx.texture_array((S, S, 6), 4, dtype="f2")
egl = ctypes.CDLL("libEGL.so.1")
egl.eglGetProcAddress.restype = ctypes.c_void_p
def glfn(name, *argtypes):
    return ctypes.CFUNCTYPE(None, *argtypes)(egl.eglGetProcAddress(name.encode()))
glGenFramebuffers = glfn("glGenFramebuffers", ctypes.c_int, ctypes.POINTER(c_uint))
glBindFramebuffer = glfn("glBindFramebuffer", c_uint, c_uint)
glFramebufferTexture = glfn("glFramebufferTexture", c_uint, c_uint, c_uint, ctypes.c_int)
glFramebufferTextureLayer = glfn("glFramebufferTextureLayer", c_uint, c_uint, c_uint, ctypes.c_int, ctypes.c_int)
glGenTextures = glfn("glGenTextures", ctypes.c_int, ctypes.POINTER(c_uint))
glBindTexture = glfn("glBindTexture", c_uint, c_uint)
glTexStorage3D = glfn("glTexStorage3D", c_uint, ctypes.c_int, c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int)
GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_DEPTH_ATTACHMENT = 0x8D40, 0x8CE0, 0x8D00
GL_TEXTURE_2D_ARRAY, GL_DEPTH_COMPONENT32F = 0x8C1A, 0x8CAC
depth = c_uint()
glGenTextures(1, ctypes.byref(depth))
glBindTexture(GL_TEXTURE_2D_ARRAY, depth.value)
glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_DEPTH_COMPONENT32F, S, S, 6)

def framebuffer(layer=None):
    fb = c_uint()
    glGenFramebuffers(1, ctypes.byref(fb))
    glBindFramebuffer(GL_FRAMEBUFFER, fb.value)
    if layer is None:
        glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, colour.glo, 0)
        glFramebufferTexture(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, depth.value, 0)
    else:
        glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, colour.glo, 0, layer)
        glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, depth.value, 0, layer)
    # The viewport is set after each use(): a detected framebuffer's size is guessed.
    return ctx.detect_framebuffer(fb.value)
layered = framebuffer()
faces = [framebuffer(layer) for layer in range(6)]

def program(vertex, fragment, geometry=None):
    source = lambda path: path.read_text() if path else None
    p = ctx.program(vertex_shader=source(vertex), fragment_shader=source(fragment),
                    geometry_shader=source(geometry))
    for name, value in [("material_color", (1.0, 1.0, 1.0)), ("use_texture", True)]:
        if name in p:
            p[name].value = value
    va = ctx.vertex_array(p, [(vbo, "3f 3f 2f", "position", "normal", "tex_coord")], ibo,
                          index_element_size=4, skip_errors=True)
    return va

def bind_common():
    model.bind_to_uniform_block(1)
    cube.bind_to_uniform_block(2)
    texture.use(location=1)
    ctx.enable(moderngl.DEPTH_TEST)

fw, st = a.framework, a.shaders
six_va = program(fw / "object_vertex.glsl", fw / "object_fragment.glsl")
def six_passes():
    bind_common()
    for face in range(6):
        faces[face].use()
        ctx.viewport = (0, 0, S, S)
        faces[face].clear(0, 0, 0, 1, depth=1.0)
        cameras[face].bind_to_uniform_block(0)
        six_va.render(moderngl.TRIANGLES)

def layered_method(vertex, geometry, instances):
    va = program(vertex, fw / "texture_to_cube_fragment.glsl", geometry)
    def run():
        bind_common()
        layered.use()
        ctx.viewport = (0, 0, S, S)
        layered.clear(0, 0, 0, 1, depth=1.0)
        va.render(moderngl.TRIANGLES, instances=instances)
    return run

methods = {
    "six_passes": six_passes,
    "gs_18_vertices": layered_method(fw / "texture_to_cube_vertex.glsl", st / "texture_to_cube_geometry.glsl", 1),
    "gs_invocations": layered_method(fw / "texture_to_cube_vertex.glsl", st / "texture_to_cube_invocations_geometry.glsl", 1),
    "instancing_gs": layered_method(st / "texture_to_cube_instancing_vertex.glsl", st / "texture_to_cube_instancing_geometry.glsl", 6),
    "instancing_vs_layer": layered_method(st / "texture_to_cube_instancing_no_gs_vertex.glsl", None, 6),
}

results, pictures = {}, {}
for name, run in methods.items():
    run(); ctx.finish()
    times = []
    for _ in range(a.reps):
        started = time.perf_counter()
        run()
        ctx.finish()
        times.append((time.perf_counter() - started) * 1000)
    results[name] = (min(times), sorted(times)[len(times) // 2])
    pictures[name] = np.frombuffer(colour.read(), "f2").reshape(6, S, S, 4).astype("f4")

print(f"native GL {ctx.info['GL_RENDERER']} | shaders {a.shaders} | cube {S}x{S} | "
      f"{scene['triangles']} triangles | reps {a.reps}")
base = results["six_passes"][1]
for name, (least, median) in results.items():
    print(f"{name:22s} median {median:8.2f} ms  min {least:8.2f} ms  vs six_passes {median / base:5.2f}x")
reference = pictures["six_passes"]
lit = int((reference[..., :3].sum(-1) > 0).sum())
for name, got in pictures.items():
    if name != "six_passes":
        difference = np.abs(got - reference).max(-1)
        print(f"check {name:22s} max diff {difference.max():.4f}  differing px "
              f"{int((difference > 1 / 256).sum())}  lit px {lit}")
