#version 450 core
// Unusual case billboards/bit_corners_rotated_strip: the strip in another order (bottom
// right, top right, bottom left, top left: the same quad, split along the other diagonal),
// the corner codes packed two bits each in the uint constant 0x8Du and unpacked with shifts
// and masks; bool and int conversions pick the signs; the view-projection built from its
// four columns.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

out vec2 tex_coord;

const uint ORDER = 0x8Du; // 1, 3, 0, 2 from the lowest bits: bit 0 = right, bit 1 = top

void main()
{
    mat4 vp = mat4(projection * view[0], projection * view[1], projection * view[2], projection * view[3]);
    vec3 right = vec3(view[0][0], view[1][0], view[2][0]);
    vec3 up = vec3(view[0][1], view[1][1], view[2][1]);

    for (uint k = 0u; k < 4u; ++k) {
        uint code = (ORDER >> (2u * k)) & 3u;
        bool is_right = bool(code & 1u);
        bool is_top = (code & 2u) != 0u;
        vec2 uv = vec2(float(is_right), float(int(is_top)));
        vec2 s = vec2(is_right ? 1 : -1, int(is_top) * 2 - 1);
        tex_coord = uv;
        gl_Position = vp * vec4(gl_in[0].gl_Position.xyz + 0.2 * (s.x * right + s.y * up), 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
