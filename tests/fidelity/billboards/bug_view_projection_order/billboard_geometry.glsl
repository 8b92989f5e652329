#version 450 core
// Fidelity case billboards/bug_view_projection_order: the matrices are multiplied as view * projection: the projection is applied first.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

const float half_size = 0.2;

out vec2 tex_coord;

void main()
{
    vec3 c = gl_in[0].gl_Position.xyz;
    vec3 r = vec3(view[0][0], view[1][0], view[2][0]) * half_size;
    vec3 u = vec3(view[0][1], view[1][1], view[2][1]) * half_size;
    mat4 mvp = view * projection; // world -> clip

    gl_Position = mvp * vec4(c - r - u, 1.0); tex_coord = vec2(0, 0); EmitVertex();
    gl_Position = mvp * vec4(c + r - u, 1.0); tex_coord = vec2(1, 0); EmitVertex();
    gl_Position = mvp * vec4(c - r + u, 1.0); tex_coord = vec2(0, 1); EmitVertex();
    gl_Position = mvp * vec4(c + r + u, 1.0); tex_coord = vec2(1, 1); EmitVertex();
    EndPrimitive();
}
