#version 450 core
// Fidelity case billboards/bug_quad_twice_as_big: the corners are centre +- right * size +- up * size with size = 2 * half_size: every quad is twice as wide and tall.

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

void main()
{
    vec3 centre = gl_in[0].gl_Position.xyz;
    float size = 2.0 * half_size; // the quad's width
    vec3 right = vec3(view[0][0], view[1][0], view[2][0]) * size;
    vec3 up = vec3(view[0][1], view[1][1], view[2][1]) * size;
    mat4 view_projection = projection * view;

    tex_coord = vec2(0.0, 0.0);
    gl_Position = view_projection * vec4(centre - right - up, 1.0);
    EmitVertex();
    tex_coord = vec2(1.0, 0.0);
    gl_Position = view_projection * vec4(centre + right - up, 1.0);
    EmitVertex();
    tex_coord = vec2(0.0, 1.0);
    gl_Position = view_projection * vec4(centre - right + up, 1.0);
    EmitVertex();
    tex_coord = vec2(1.0, 1.0);
    gl_Position = view_projection * vec4(centre + right + up, 1.0);
    EmitVertex();
    EndPrimitive();
}
