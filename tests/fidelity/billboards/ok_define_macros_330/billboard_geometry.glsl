#version 330 core
// Fidelity case billboards/ok_define_macros_330: correct, written differently: GLSL 3.30 (uniform block without a binding), the emit written as a #define macro.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

#define HALF_SIZE 0.2
#define CORNER(SX, SY) \
    tex_coord = vec2(0.5 + 0.5 * (SX), 0.5 + 0.5 * (SY)); \
    gl_Position = clip_centre + (SX) * clip_right + (SY) * clip_up; \
    EmitVertex();

out vec2 tex_coord;

void main()
{
    vec3 right = HALF_SIZE * vec3(view[0][0], view[1][0], view[2][0]);
    vec3 up = HALF_SIZE * vec3(view[0][1], view[1][1], view[2][1]);
    mat4 vp = projection * view;

    // the transform is linear: project the centre and the two axes once
    vec4 clip_centre = vp * vec4(gl_in[0].gl_Position.xyz, 1.0);
    vec4 clip_right = vp * vec4(right, 0.0);
    vec4 clip_up = vp * vec4(up, 0.0);

    CORNER(-1.0, -1.0)
    CORNER( 1.0, -1.0)
    CORNER(-1.0,  1.0)
    CORNER( 1.0,  1.0)
    EndPrimitive();
}
