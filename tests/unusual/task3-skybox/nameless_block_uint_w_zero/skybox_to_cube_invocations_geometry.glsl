#version 450 core
// Unusual case task3-skybox/nameless_block_uint_w_zero: no instance name on the output block,
// the face as a uint from gl_InvocationID, the view applied with w = 0 (drops the
// translation), bool/int conversions and numbers as 0x3, 3u, 1e-0.

layout(triangles, invocations = 0x6) in;
layout(triangle_strip, max_vertices = 3u) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in VertexData {
    vec3 direction;
} gs_in[];

out VertexData {
    vec3 direction;
};

void main()
{
    uint face = uint(gl_InvocationID);
    bool valid = bool(int(face < 6u));
    if (!valid)
        return;
    for (uint i = 0u; i < 3u; i++) {
        vec4 c = cube_projection * (cube_views[face] * vec4(gl_in[i].gl_Position.xyz, 0));
        c.z = c.w * 1e-0;
        gl_Layer = int(face);
        gl_Position = c;
        direction = gs_in[i].direction;
        EmitVertex();
    }
    EndPrimitive();
}
