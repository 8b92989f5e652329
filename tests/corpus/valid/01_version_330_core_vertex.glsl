#version 330 core

// GLSL 3.30 core with loose uniforms (no blocks, no layouts) and in/out
// variables without locations, as the lab's older framework shaders use.

uniform mat4 projection;
uniform mat4 view;
uniform mat4 model;
uniform mat3 normal_matrix3;

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out vec3 fs_position;
out vec3 fs_normal;
out vec2 fs_tex_coord;

void main()
{
    vec4 position_ws = model * vec4(position, 1.0);
    fs_position = position_ws.xyz;
    fs_normal = normal_matrix3 * normal;
    fs_tex_coord = tex_coord;
    gl_Position = projection * view * position_ws;
}
