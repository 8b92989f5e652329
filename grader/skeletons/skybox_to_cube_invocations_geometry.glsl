#version 450 core

// Task 3, optional part: an instanced geometry shader for the skybox.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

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
    // TODO Task 3 (optional): Emit one skybox triangle into the face given by
    // gl_InvocationID, as in skybox_to_cube_geometry.glsl but for a single face.
    // At the moment nothing is emitted.
}
