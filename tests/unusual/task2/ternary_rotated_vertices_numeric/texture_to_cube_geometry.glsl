#version 450 core
// Unusual case task2/ternary_rotated_vertices_numeric: each triangle emitted starting from
// its second vertex (1, 2, 0: the same triangle, culling is off), the index by a ternary
// inside the emitting loop; the position multiplied as a row vector by the transposed
// matrix; numbers as 6u, 0x3, 1e0.

layout(triangles) in;
layout(triangle_strip, max_vertices = 0x12) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6u];
    vec3 cube_center;
};

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    for (uint face = 0u; face < 6u; ++face) {
        mat4 vp_t = transpose(cube_projection * cube_views[face]);
        for (int k = 0; k < 0x3; k++) {
            int i = k == 2 ? 0 : k + 1;
            gl_Layer = int(face);
            gl_Position = vec4(gl_in[i].gl_Position.xyz, 1e0) * vp_t;
            out_data.position_ws = in_data[i].position_ws;
            out_data.normal_ws = in_data[i].normal_ws;
            out_data.tex_coord = in_data[i].tex_coord;
            EmitVertex();
        }
        EndPrimitive();
    }
}
