#version 450 core

// Task 2, optional part: layered rendering of the skybox into all six cube-map faces.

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
    // TODO Task 2 (optional): At the moment the triangle is only sent to the
    // first face (+X). Emit it once for each of the six faces, with gl_Layer set
    // to the face index. Only the rotation of each face camera matters for the
    // skybox, and .xyww keeps it on the far plane.
    mat4 rotation = mat4(mat3(cube_views[0]));

    for (int i = 0; i < 3; i++) {
        gl_Layer = 0;
        gl_Position = (cube_projection * rotation * gl_in[i].gl_Position).xyww;
        out_data.direction = in_data[i].direction;
        EmitVertex();
    }
    EndPrimitive();
}
