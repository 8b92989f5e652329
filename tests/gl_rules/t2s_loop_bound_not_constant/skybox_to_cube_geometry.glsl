#version 450 core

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

void main()
{
    int faces = cube_views.length(); // není const
    for (int face = 0; face < faces; face++) {
        // Only the rotation of the face camera matters for the skybox.
        mat4 rotation = mat4(mat3(cube_views[face]));

        for (int i = 0; i < 3; i++) {
            gl_Layer = face;
            // .xyww puts the skybox on the far plane.
            gl_Position = (cube_projection * rotation * gl_in[i].gl_Position).xyww;
            out_data.direction = in_data[i].direction;
            EmitVertex();
        }
        EndPrimitive();
    }
}
