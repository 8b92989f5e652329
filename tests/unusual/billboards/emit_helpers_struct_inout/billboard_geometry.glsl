#version 450 core
// Unusual case billboards/emit_helpers_struct_inout: the camera's axes in a struct passed
// to helpers; EmitVertex() called from a helper that takes out and inout parameters.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

out vec2 tex_coord;

struct Basis {
    vec3 right;
    vec3 up;
    float half_extent;
};

Basis camera_basis(const in mat4 v, float h)
{
    Basis b;
    b.right = vec3(v[0].x, v[1].x, v[2].x);
    b.up = vec3(v[0].y, v[1].y, v[2].y);
    b.half_extent = h;
    return b;
}

// Computes the corner, writes it out through `clip`, emits it and counts it.
void emit_corner(in Basis b, in vec3 centre, in vec2 uv, in mat4 vp, out vec4 clip, inout int emitted)
{
    vec2 s = uv * 2.0 - 1.0; // -1 or +1 on each axis
    clip = vp * vec4(centre + (s.x * b.right + s.y * b.up) * b.half_extent, 1.0);
    tex_coord = uv;
    gl_Position = clip;
    EmitVertex();
    emitted += 1;
}

void main()
{
    Basis b = camera_basis(view, 0.2);
    mat4 vp = projection * view;
    vec3 c = gl_in[0].gl_Position.xyz;
    vec4 last;
    int n = 0;
    emit_corner(b, c, vec2(0.0, 0.0), vp, last, n);
    emit_corner(b, c, vec2(1.0, 0.0), vp, last, n);
    emit_corner(b, c, vec2(0.0, 1.0), vp, last, n);
    emit_corner(b, c, vec2(1.0, 1.0), vp, last, n);
    if (n == 4)
        EndPrimitive();
}
