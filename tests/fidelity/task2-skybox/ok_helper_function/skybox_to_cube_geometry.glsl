#version 450 core
// Fidelity case task2-skybox/ok_helper_function: correct, written differently: a helper emits one face, called from a while loop.

// Task 2, optional part (reference solution): layered rendering of the skybox
// into all six cube-map faces. Each input triangle is emitted once per face.

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
    vec3 cube_center;
};

in VertexData {
    vec3 direction;
} in_data[];

out VertexData {
    vec3 direction;
} out_data;

void emit_face(int face)
{
    mat3 rotation = mat3(cube_views[face]);
    for (int i = 0; i < 3; i++) {
        gl_Layer = face;
        gl_Position = (cube_projection * vec4(rotation * gl_in[i].gl_Position.xyz, 1.0)).xyww;
        out_data.direction = in_data[i].direction;
        EmitVertex();
    }
    EndPrimitive();
}

void main()
{
    int face = 0;
    while (face < 6) {
        emit_face(face);
        face++;
    }
}
