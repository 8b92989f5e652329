#version 450 core
// Fidelity case billboards/ok_transpose_helper_crlf: correct, written differently: the axes from transpose(mat3(view)), a helper emits one corner, CRLF line endings.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

// Half the width (and height) of a particle's quad, in world units.
const float half_size = 0.2;

out vec2 tex_coord;

vec3 g_centre;
vec3 g_right;
vec3 g_up;

void emit_corner(float u, float v)
{
    vec3 p = g_centre + g_right * ((u - 0.5) * 2.0 * half_size) + g_up * ((v - 0.5) * 2.0 * half_size);
    gl_Position = projection * view * vec4(p, 1.0);
    tex_coord = vec2(u, v);
    EmitVertex();
}

void main()
{
    mat3 camera_axes = transpose(mat3(view)); // rotation part inverted = camera -> world
    g_centre = gl_in[0].gl_Position.xyz;
    g_right = camera_axes[0];
    g_up = camera_axes[1];

    emit_corner(0.0, 0.0);
    emit_corner(1.0, 0.0);
    emit_corner(0.0, 1.0);
    emit_corner(1.0, 1.0);
    EndPrimitive();
}
