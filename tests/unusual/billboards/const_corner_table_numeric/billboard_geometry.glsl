#version 450 core
// Unusual case billboards/const_corner_table_numeric: the four corners in a const array
// built with an unsized array constructor, emitted by a loop over its .length(); numbers
// written as .5, 2e-1, 1e0, 0x4 and 1u.

layout(points) in;
layout(triangle_strip, max_vertices = 0x4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

out vec2 tex_coord;

const float half_size = 2e-1;
const vec2 CORNERS[] = vec2[](vec2(-1e0, -1.), vec2(+1.0, -.1e1), vec2(-1., 1e+0), vec2(1.0f, 1.0F));

void main()
{
    mat4 view_projection = projection * view;
    vec3 right = vec3(view[0u][0u], view[1u][0u], view[2u][0u]);
    vec3 up = vec3(view[0][0x1], view[1][01], view[2][1u]);
    for (uint k = 0u; k < uint(CORNERS.length()); k += 1u) {
        vec2 o = CORNERS[k];
        tex_coord = o * .5 + .5;
        gl_Position = view_projection * vec4(gl_in[0].gl_Position.xyz + (o.x * right + o.y * up) * half_size, 1e0);
        EmitVertex();
    }
    EndPrimitive();
}
