#version 450 core
// Fidelity case billboards/ok_strip_order_tl_first: correct, written differently: the strip runs TL, BL, TR, BR (the other diagonal, the same quad with the same texture coordinates), normalized axes.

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
    vec3 right = normalize(vec3(view[0][0], view[1][0], view[2][0]));
    vec3 up = normalize(vec3(view[0][1], view[1][1], view[2][1]));
    mat4 view_projection = projection * view;

    vec3 bottom_left = centre - half_size * (right + up);
    vec3 edge_x = 2.0 * half_size * right;
    vec3 edge_y = 2.0 * half_size * up;

    // top left
    tex_coord = vec2(0.0, 1.0);
    gl_Position = view_projection * vec4(bottom_left + edge_y, 1.0);
    EmitVertex();
    // bottom left
    tex_coord = vec2(0.0, 0.0);
    gl_Position = view_projection * vec4(bottom_left, 1.0);
    EmitVertex();
    // top right
    tex_coord = vec2(1.0, 1.0);
    gl_Position = view_projection * vec4(bottom_left + edge_x + edge_y, 1.0);
    EmitVertex();
    // bottom right
    tex_coord = vec2(1.0, 0.0);
    gl_Position = view_projection * vec4(bottom_left + edge_x, 1.0);
    EmitVertex();
    EndPrimitive();
}
