#version 450 core

// Task 2 (reference solution): layered rendering into all six cube-map faces.
// Each input triangle is emitted six times (18 vertices), once per face.
// The per-vertex data computed in the vertex shader is copied unchanged;
// only gl_Position and gl_Layer differ between the faces.

layout(triangles) in;
layout(triangle_strip) out;
layout(max_vertices = 18) out; // 6 stěn × 3 vrcholy

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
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
    for (int face = 0; face < 6; face++) {
        for (int i = 0; i < 3; i++) {
            // gl_Layer selects the cube-map face that receives this primitive.
            gl_Layer = face;
            // The vertex shader left gl_Position in world space.
            gl_Position = cube_projection * cube_views[face] * gl_in[i].gl_Position;

            out_data.position_ws = in_data[i].position_ws;
            out_data.normal_ws = in_data[i].normal_ws;
            out_data.tex_coord = in_data[i].tex_coord;

            EmitVertex();
        }
        EndPrimitive();
    }
}
