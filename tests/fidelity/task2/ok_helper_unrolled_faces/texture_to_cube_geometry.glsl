#version 450 core
// Fidelity case task2/ok_helper_unrolled_faces: correct, written differently: a helper emits one face and main calls it six times, unrolled.

// Task 2 (reference solution): layered rendering into all six cube-map faces.
// Each input triangle is emitted six times (18 vertices), once per face.
// The per-vertex data computed in the vertex shader is copied unchanged;
// only gl_Position and gl_Layer differ between the faces.

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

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

// Emits the input triangle into cube-map face `face` as one separate strip.
void emit_face(int face)
{
    mat4 view_projection = cube_projection * cube_views[face];
    for (int i = 0; i < 3; i++) {
        out_data.position_ws = in_data[i].position_ws;
        out_data.normal_ws = in_data[i].normal_ws;
        out_data.tex_coord = in_data[i].tex_coord;
        gl_Position = view_projection * gl_in[i].gl_Position;
        gl_Layer = face;
        EmitVertex();
    }
    EndPrimitive();
}

void main()
{
    emit_face(0);
    emit_face(1);
    emit_face(2);
    emit_face(3);
    emit_face(4);
    emit_face(5);
}
